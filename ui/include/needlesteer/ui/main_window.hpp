#pragma once
// NeedleSteer's main window: the planning workflow as steps (Import → Segment → Mesh → Plan → Guide →
// Replay) on the left, each with its panel; three slice views, the 3D view and the two views resliced
// along the trajectory on the right; menus, undo/redo, recent files, a progress bar with Cancel for the
// long work, and errors shown inline in the window. The long work itself (import, DICOM scan, segmentation,
// meshing, dry run, on a worker thread) is the WorkflowController's: the window starts it and shows what it
// hands back.
#include <Eigen/Core>
#include <QMainWindow>
#include <QString>
#include <QTimer>
#include <array>
#include <memory>
#include <vector>

#include "needlesteer/engine/closed_loop.hpp"
#include "needlesteer/io/guidance/guidance_session.hpp"

#include "needlesteer/ui/workflow_steps.hpp"

class QAction;
class QLabel;
class QListWidget;
class QMenu;
class QProgressBar;
class QPushButton;
class QStackedWidget;

namespace needlesteer::ui {

class ArCameraView;
class CaseDocument;
class GuidePanel;
class GuidePlots;
class ImportPanel;
class ReplayPanel;
class RobotPanel;
class MeshPanel;
class PlanPanel;
class ResliceView;
class SceneView;
class SegmentPanel;
class SliceView;
class TaskRunner;
class WorkflowController;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  SceneView* sceneView() const { return sceneView_; }
  SliceView* sliceView(int i) const { return slices_[static_cast<size_t>(i)]; }  // axial, coronal, sagittal
  ResliceView* resliceView(int i) const { return reslices_[static_cast<size_t>(i)]; }  // in-plane, needle's eye
  CaseDocument* document() const { return document_; }
  TaskRunner* tasks() const { return tasks_; }
  WorkflowController* workflow() const { return workflow_; }
  ImportPanel* importPanel() const { return importPanel_; }
  SegmentPanel* segmentPanel() const { return segmentPanel_; }
  MeshPanel* meshPanel() const { return meshPanel_; }
  PlanPanel* planPanel() const { return planPanel_; }
  GuidePanel* guidePanel() const { return guidePanel_; }
  GuidePlots* guidePlots() const { return guidePlots_; }
  RobotPanel* robotPanel() const { return robotPanel_; }
  ArCameraView* arView() const { return arView_; }
  ReplayPanel* replayPanel() const { return replayPanel_; }
  QAction* emergencyStopAction() const { return emergencyStopAction_; }
  QPushButton* emergencyStopButton() const { return emergencyStopButton_; }
  QAction* undoAction() const { return undoAction_; }
  QAction* redoAction() const { return redoAction_; }

  // The workflow.
  Step currentStep() const { return currentStep_; }
  bool goToStep(Step step);  // false (and nothing changes) when the step's inputs are missing
  bool stepEnabled(Step step) const;
  QString stepToolTip(Step step) const;
  // The last error shown in the window (inline), empty when none since the last success.
  QString lastError() const { return lastError_; }
  // Blocks, processing events, until the background work (and the demo's chain) is done; for tests.
  void waitForIdle();

  // The text of the About box (also shown by tests, without a modal dialog).
  static QString aboutText();

 public slots:
  // One click: the demo phantom generated, imported, segmented, meshed and planned from its thread.
  void openDemoCase();
  // The single steps (each runs in the background where it takes time).
  void importDemoPhantom();
  void importPath(const QString& path, const QString& seriesUid = {});
  void scanFolder(const QString& folder);
  void segmentNow();
  void meshNow();
  void planFromThread();
  void dryRun();
  bool saveCaseTo(const QString& folder);
  bool openCaseFrom(const QString& folder);
  // Offers to restore the autosaved case when the last session ended without saving it.
  void offerRecovery();
  void showAbout();
  // Stops the robot and the live session at once, in any step (the toolbar's button, Esc).
  void emergencyStop();

 protected:
  void closeEvent(QCloseEvent* event) override;

 private:
  void createViews();
  // The Guide and Replay steps (main_window_guidance.cpp).
  void createGuidance();
  void arrangeViews(Step step);
  void updateTrackingCheck();
  void showGuidanceFrame(const io::GuidanceFrame& frame);
  void showReplayState(const std::vector<Eigen::Vector3d>& needle, const Eigen::Matrix3Xd& displacements,
                       const engine::Scenario& scenario);
  void createPanels();
  void createActions();
  void createMenusAndToolbar();
  void connectDocument();
  void connectWorkflow();
  void refreshSteps();
  void refreshScene();
  void refreshTrajectory();
  void showSupports(bool inScene);
  void showError(const QString& message);
  void clearError();
  void addRecentFile(const QString& path);
  void rebuildRecentMenu();
  void continueDemo();
  void previewThresholds();
  void placePoint(const Eigen::Vector3d& lpsMm);
  void openImageDialog();
  void openFolderDialog();
  void openCaseDialog();
  bool saveCase();
  bool saveCaseAs();
  // Asks to save unsaved changes before they would be replaced; false when the user cancels.
  bool maybeSave();
  void setLanguage(const QString& code);

  CaseDocument* document_ = nullptr;
  TaskRunner* tasks_ = nullptr;
  WorkflowController* workflow_ = nullptr;  // the background work: import, segment, mesh, dry run
  Step currentStep_ = Step::Import;
  bool demoChain_ = false;
  QString lastError_;

  SceneView* sceneView_ = nullptr;
  std::array<SliceView*, 3> slices_{};
  std::array<ResliceView*, 2> reslices_{};
  QListWidget* stepList_ = nullptr;
  QStackedWidget* panels_ = nullptr;
  QLabel* errorBanner_ = nullptr;
  ImportPanel* importPanel_ = nullptr;
  SegmentPanel* segmentPanel_ = nullptr;
  MeshPanel* meshPanel_ = nullptr;
  PlanPanel* planPanel_ = nullptr;
  GuidePanel* guidePanel_ = nullptr;
  GuidePlots* guidePlots_ = nullptr;
  RobotPanel* robotPanel_ = nullptr;
  ArCameraView* arView_ = nullptr;
  ReplayPanel* replayPanel_ = nullptr;
  std::array<QWidget*, 6> viewBoxes_{};  // the titled boxes of the six planning views
  QWidget* arBox_ = nullptr;
  QWidget* plotsBox_ = nullptr;
  QAction* emergencyStopAction_ = nullptr;
  QPushButton* emergencyStopButton_ = nullptr;
  struct ReplayStress;  // the force field that gives a replayed state its stresses
  std::unique_ptr<ReplayStress> replayStress_;
  double dryRunStressScale_ = 0.0;  // the largest stress of the dry run's frames so far [Pa]
  QProgressBar* progress_ = nullptr;
  QPushButton* cancel_ = nullptr;
  QLabel* hint_ = nullptr;
  QTimer previewTimer_;

  QAction* openDemoAction_ = nullptr;
  QAction* openImageAction_ = nullptr;
  QAction* openFolderAction_ = nullptr;
  QAction* openCaseAction_ = nullptr;
  QAction* saveAction_ = nullptr;
  QAction* saveAsAction_ = nullptr;
  QAction* undoAction_ = nullptr;
  QAction* redoAction_ = nullptr;
  QAction* resetCameraAction_ = nullptr;
  QAction* quitAction_ = nullptr;
  QAction* aboutAction_ = nullptr;
  QMenu* recentMenu_ = nullptr;
};

}  // namespace needlesteer::ui
