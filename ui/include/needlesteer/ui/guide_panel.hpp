#pragma once
// The Guide step's panel: starts, pauses, resumes and stops the live guidance session
// (io::GuidanceSession: the controller and its plant on a worker thread, recorded), polls it at the
// view rate and hands each new frame to the views (frameReady) and the plot points to the plots. With a
// robot link (the robot panel's), each command also goes to the robot while it is inserting.
#include <QElapsedTimer>
#include <QTimer>
#include <QWidget>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "needlesteer/io/guidance/foam_registration.hpp"
#include "needlesteer/io/guidance/guidance_session.hpp"

class QCheckBox;
class QLabel;
class QPushButton;

namespace needlesteer::ui {

class GuidePlots;

class GuidePanel : public QWidget {
  Q_OBJECT
 public:
  explicit GuidePanel(GuidePlots* plots, QWidget* parent = nullptr);
  ~GuidePanel() override;

  // What the next session runs (the planned case as a scenario) and what its recording is named after.
  void setScenario(const engine::Scenario& scenario, const QString& caseName, const std::string& caseJson = "{}");
  // The case cannot be simulated (no mesh, no supports, ...): nothing to start, and the panel says why.
  void setScenarioError(const QString& why);
  bool hasScenario() const { return hasScenario_; }
  // The robot the commands go to while it inserts (not owned; nullptr: simulation only).
  void setRobotLink(io::RobotLink* link) { robot_ = link; }
  // A tracking check for the next sessions (polled on the session's worker thread: it must be
  // thread-safe and own what it reads). False pauses the insertion ("tracking data stale").
  void setTrackingCheck(std::function<bool()> fresh) { trackingFresh_ = std::move(fresh); }
  // The registration for the next sessions: model (image, tracker) frame → robot frame.
  void setRobotFromModel(const Eigen::Isometry3d& robotFromModel) { robotFromModel_ = robotFromModel; }
  const Eigen::Isometry3d& robotFromModel() const { return robotFromModel_; }
  // The real foam's marker observations for the next sessions (nothing set: the foam is simulated).
  // Used only when "Real foam" is ticked; polled on the session's worker thread.
  void setMarkerSource(std::function<std::optional<std::vector<engine::Vec3>>()> source) { markerSource_ = std::move(source); }
  QCheckBox* realFoamBox() const { return realFoam_; }
  // The real foam's registration (io/foam_registration.hpp): the markers the source gives now, fitted
  // onto the model's at rest. A real foam is guided only once registered: its markers then reach the
  // controller in the model's frame, and the robot's poses go through robotFromModel · trackerFromModel.
  const std::optional<io::FoamRegistration>& foamRegistration() const { return foamRegistration_; }
  QPushButton* registerFoamButton() const { return registerFoam_; }
  QLabel* foamRegistrationLabel() const { return foamLabel_; }
  // Where recordings go (default: the application's data folder, recordings/).
  void setRecordingFolder(const QString& folder) { recordingFolder_ = folder; }
  QString recordingFolder() const { return recordingFolder_; }

  io::GuidanceSession* session() const { return session_.get(); }
  QString lastRecording() const { return lastRecording_; }
  QPushButton* startButton() const { return start_; }
  QPushButton* pauseButton() const { return pause_; }
  QPushButton* stopButton() const { return stop_; }
  QLabel* statusLabel() const { return status_; }
  double viewFps() const { return fps_; }
  // The top of the stress colour scale: the largest von Mises stress seen in this session [Pa].
  double stressScale() const;

 public slots:
  bool startSession();
  bool registerFoam();
  void togglePause();
  void stopSession();
  // Stops the session at once (and STOP to the robot through the session); safe in any state.
  void emergencyStop();

 signals:
  void frameReady(const io::GuidanceFrame& frame);
  // Just before a session starts (direct connections: the last moment to set its tracking check).
  void aboutToStart();
  // Before the foam's registration reads the markers (direct connections: set the marker source).
  void aboutToRegister();
  void started();
  // The session ended: its status ("reached", "cancelled", ...) and the recording's path.
  void finished(const QString& status, const QString& recording);
  void failed(const QString& message);

 private:
  void poll();
  void refresh();

  GuidePlots* plots_ = nullptr;
  engine::Scenario scenario_;
  bool hasScenario_ = false;
  QString scenarioError_;
  QString caseName_;
  std::string caseJson_ = "{}";
  io::RobotLink* robot_ = nullptr;
  std::function<bool()> trackingFresh_;
  std::function<std::optional<std::vector<engine::Vec3>>()> markerSource_;
  Eigen::Isometry3d robotFromModel_ = Eigen::Isometry3d::Identity();
  std::optional<io::FoamRegistration> foamRegistration_;
  std::vector<engine::Vec3> registeredModel_;  // the model's markers it was made for
  QString recordingFolder_;
  QString lastRecording_;
  std::unique_ptr<io::GuidanceSession> session_;
  QTimer timer_;
  QElapsedTimer fpsClock_;
  QElapsedTimer plotClock_;
  std::vector<io::GuidancePlotPoint> pendingPlot_;
  int framesSinceFps_ = 0;
  double fps_ = 0;
  double stressScale_ = 0;

  QPushButton *start_ = nullptr, *pause_ = nullptr, *stop_ = nullptr;
  QCheckBox* followRobot_ = nullptr;
  QCheckBox* realFoam_ = nullptr;
  QPushButton* registerFoam_ = nullptr;
  QLabel* foamLabel_ = nullptr;
  QLabel *status_ = nullptr, *readout_ = nullptr, *recordingLabel_ = nullptr;
};

}  // namespace needlesteer::ui
