#pragma once
// Step 4, Plan: the trajectory from the thread's centerline, or control points placed by clicking in the
// slices, dragged, inserted and deleted; its length, curvature and clearance to the obstacles; the position
// along it that the resliced views show; and the dry run of the closed loop.
#include <QWidget>

class QComboBox;

#include "needlesteer/io/files/case_file.hpp"

class QLabel;
class QPushButton;
class QSlider;
class QTableWidget;

namespace needlesteer::ui {

class PlanPanel : public QWidget {
  Q_OBJECT
 public:
  explicit PlanPanel(QWidget* parent = nullptr);

  void showTrajectory(const io::Case& c, const io::TrajectoryMetrics& metrics);
  void setDryRunResult(const QString& html);
  // The supports of the case's model: the selector shown in the list, and what it selects on the mesh (a
  // count of nodes, or the reason it selects nothing usable).
  void showSupports(const engine::SupportSelector& selector, int nodes, const QString& error);
  QComboBox* supportsBox() const { return supports_; }
  QLabel* supportsLabel() const { return supportsInfo_; }
  // The case changed since the dry run shown (`why`: what changed): its result is kept, greyed, under a
  // notice to run it again. Nothing happens when no result is shown.
  void markDryRunOutOfDate(const QString& why);
  bool dryRunOutOfDate() const { return dryRunOutOfDate_; }
  int selectedPoint() const;
  void selectPoint(int index);
  bool placementMode() const;
  double arcPosition() const;  // mm from the entry

  QPushButton* fromThreadButton() const { return fromThread_; }
  QPushButton* placeButton() const { return place_; }
  QPushButton* deleteButton() const { return delete_; }
  QPushButton* dryRunButton() const { return dryRun_; }
  QTableWidget* pointTable() const { return table_; }
  QLabel* metricsLabel() const { return metrics_; }
  QLabel* dryRunLabel() const { return dryRunResult_; }

 signals:
  void fromThreadRequested();
  void placementToggled(bool on);
  void deleteRequested(int index);
  void clearRequested();
  void selectionChanged(int index);
  void arcPositionChanged(double mm);
  void dryRunRequested();
  void supportsChosen(const engine::SupportSelector& selector);

 private:
  QPushButton* fromThread_ = nullptr;
  QPushButton* place_ = nullptr;
  QPushButton* delete_ = nullptr;
  QPushButton* clear_ = nullptr;
  QPushButton* dryRun_ = nullptr;
  QTableWidget* table_ = nullptr;
  QLabel* metrics_ = nullptr;
  QLabel* dryRunResult_ = nullptr;
  QComboBox* supports_ = nullptr;
  QLabel* supportsInfo_ = nullptr;
  QString dryRunHtml_;  // the result shown, as it came
  bool dryRunOutOfDate_ = false;
  QSlider* arc_ = nullptr;
  QLabel* arcLabel_ = nullptr;
  double length_ = 0.0;
};

}  // namespace needlesteer::ui
