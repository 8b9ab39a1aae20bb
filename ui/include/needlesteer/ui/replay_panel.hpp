#pragma once
// Step 6, Replay: opens a recording (docs/recording-format.md) and plays it back on a timeline (play,
// pause, speed, step, seek) through io::ReplayTimeline; shows its summary, the state at the current time
// and the tip error against depth of the whole session with a marker at the current time; exports it to
// CSV; and re-simulates the recorded scenario (its metadata's scenario JSON) with other controller
// parameters on a worker thread, next to what was recorded. The panel draws no 3D: it hands every
// snapshot, and the simulation state with the scenario it belongs to, to the views by signals.
#include <Eigen/Core>
#include <QPointF>
#include <QString>
#include <QStringList>
#include <QWidget>
#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "needlesteer/engine/closed_loop.hpp"
#include "needlesteer/io/recording/replay_timeline.hpp"

class QComboBox;
class QDoubleSpinBox;
class QElapsedTimer;
class QGroupBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QSlider;
class QSpinBox;
class QTimer;

namespace QtCharts {
class QChartView;
class QLineSeries;
}  // namespace QtCharts

namespace needlesteer::ui {

class TaskRunner;

// What the re-simulation changes in the recorded scenario: the controller simulation's parameters (the
// plant, the "patient", stays as recorded). SI units.
struct ResimulationParameters {
  double tissueE = 1300.0;  // controller.tissue.E [Pa]
  double muN = 0.1;         // controller.mu_n
  double dN = 0.007;        // controller.d_n [m]
  double eta = 0.2;         // controller.eta
  double maxSpeed = 0.025;  // controller.max_speed [m/s]
  int maxCommands = 3000;   // max_commands
};

class ReplayPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ReplayPanel(QWidget* parent = nullptr);
  ~ReplayPanel() override;

  // Opens a recording; on failure the error is shown (errorText()) and the recording shown before, if
  // any, stays open.
  bool openRecording(const QString& path);
  bool hasRecording() const { return timeline_ != nullptr; }
  QString recordingPath() const;
  const io::RecordingSummary& summary() const { return summary_; }
  QString summaryText() const;
  QString errorText() const;  // the last error shown, empty after a success
  // The scenario of the recording's metadata, when it parses (otherwise scenarioError() says why).
  const std::optional<engine::Scenario>& scenario() const { return scenario_; }
  QString scenarioError() const { return scenarioError_; }

  // The timeline. Times in s of recording time.
  double currentTime() const { return currentTime_; }
  const io::RecordingSnapshot& currentSnapshot() const { return snapshot_; }
  bool playing() const;
  bool atEnd() const;
  double speed() const;
  bool setSpeed(double factor);  // one of the speeds the panel offers, 0.25 … 4
  void play();
  void pause();
  bool seek(double time);
  bool stepForward();   // to the next time at which anything was recorded
  bool stepBackward();  // to the time of the sample before the current one
  // What the play timer does on each tick, with the wall time since the last: for tests.
  bool advance(double wallSeconds);
  QString stateText() const;

  // The plot: (depth, tip error) of every controller state [mm], and the marker's depth [mm] (NaN without one).
  std::vector<QPointF> errorDepthPoints() const { return points_; }
  // The same of the last re-simulation (the plant's tip error against its depth), drawn over it.
  std::vector<QPointF> resimulatedPoints() const { return resimPoints_; }
  double markerDepthMm() const { return markerDepthMm_; }

  // Exports the recording to CSV files in `folder`; returns the files written (empty on error, shown).
  QStringList exportCsv(const QString& folder);
  QString exportText() const;  // what the panel says it wrote

  // Re-simulation: the spin boxes' values, prefilled from the recorded scenario's controller.
  ResimulationParameters resimulationParameters() const;
  void setResimulationParameters(const ResimulationParameters& parameters);
  // Starts the re-simulation in the background (false when there is no scenario, the parameters are
  // invalid or a task runs; the reason is shown). resimulated() follows when it ends.
  bool resimulate(const ResimulationParameters& parameters);
  bool resimulate();  // with the spin boxes' values
  void cancelResimulation();
  TaskRunner* tasks() const { return tasks_; }
  const std::optional<engine::ClosedLoopReport>& lastResimulation() const { return lastReport_; }
  QString comparisonText() const;
  // The recorded tip error: of the last controller state, and the mean over those with the needle in
  // (depth > 0) [m]; nullopt without controller states.
  std::optional<double> recordedFinalError() const { return summary_.finalError; }
  std::optional<double> recordedMeanError() const { return recordedMean_; }

  QPushButton* openButton() const { return open_; }
  QPushButton* playButton() const { return play_; }
  QPushButton* stepBackButton() const { return back_; }
  QPushButton* stepForwardButton() const { return forward_; }
  QPushButton* exportButton() const { return export_; }
  QPushButton* resimulateButton() const { return resimulate_; }
  QSlider* timeSlider() const { return slider_; }

 signals:
  void recordingOpened(const QString& path);
  // At every time shown (seek, step, play).
  void snapshotChanged(const needlesteer::io::RecordingSnapshot& snapshot);
  // When the snapshot has a simulation state and the recording's scenario parsed: the needle nodes and
  // the tissue displacements [m] of the plant's mesh, engine::sceneDescription(scenario.plant).mesh
  // (columns in its node order; none when the recording holds none).
  void simulationShown(const std::vector<Eigen::Vector3d>& needleNodes, const Eigen::Matrix3Xd& tissueDisplacements,
                       const needlesteer::engine::Scenario& scenario);
  void csvExported(const QStringList& files);
  // After a re-simulation ran to its end or was cancelled (status "cancelled").
  void resimulated(const needlesteer::engine::ClosedLoopReport& report);
  void errorShown(const QString& message);

 private:
  void chooseRecording();
  void chooseCsvFolder();
  void togglePlay();
  void tick();
  void showSnapshot(const io::RecordingSnapshot& snapshot);
  void showError(const QString& message);
  void clearError();
  void loadPlot();
  void updateControls();
  void updateMarker();
  void fillResimulationBoxes(const engine::Scenario& scenario);
  void showComparison();

  std::unique_ptr<io::ReplayTimeline> timeline_;
  io::RecordingSummary summary_;
  io::RecordingSnapshot snapshot_;
  std::optional<engine::Scenario> scenario_;
  QString scenarioError_;
  int plantMeshNodes_ = 0;
  double currentTime_ = 0;
  std::vector<QPointF> points_;
  std::vector<QPointF> resimPoints_;
  double markerDepthMm_ = 0;
  double yMax_ = 1;  // the plot's top [mm]
  std::optional<double> recordedMean_;
  std::optional<engine::ClosedLoopReport> lastReport_;
  ResimulationParameters prefill_;  // exact, as the scenario (or the caller) gave them
  std::array<double, 5> shown_{};   // what the boxes showed of them (E, μ_n, d_n mm, η, mm/s)
  QString error_;

  TaskRunner* tasks_ = nullptr;
  QTimer* timer_ = nullptr;
  std::unique_ptr<QElapsedTimer> clock_;

  QPushButton* open_ = nullptr;
  QLabel* summaryLabel_ = nullptr;
  QLabel* errorLabel_ = nullptr;
  QSlider* slider_ = nullptr;
  QLabel* timeLabel_ = nullptr;
  QPushButton* back_ = nullptr;
  QPushButton* play_ = nullptr;
  QPushButton* forward_ = nullptr;
  QComboBox* speed_ = nullptr;
  QLabel* stateLabel_ = nullptr;
  QtCharts::QChartView* chart_ = nullptr;
  QtCharts::QLineSeries* errorSeries_ = nullptr;
  QtCharts::QLineSeries* resimSeries_ = nullptr;
  QtCharts::QLineSeries* markerSeries_ = nullptr;
  QPushButton* export_ = nullptr;
  QLabel* exportLabel_ = nullptr;
  QGroupBox* resimBox_ = nullptr;
  QDoubleSpinBox* tissueE_ = nullptr;
  QDoubleSpinBox* muN_ = nullptr;
  QDoubleSpinBox* dN_ = nullptr;
  QDoubleSpinBox* eta_ = nullptr;
  QDoubleSpinBox* maxSpeed_ = nullptr;
  QSpinBox* maxCommands_ = nullptr;
  QPushButton* resimulate_ = nullptr;
  QPushButton* cancel_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QLabel* comparisonLabel_ = nullptr;
};

}  // namespace needlesteer::ui
