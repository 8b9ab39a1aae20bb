#pragma once
// NeedleSteer's main window: menus, toolbar, status bar and the 3D view.
#include <QMainWindow>

class QAction;

namespace needlesteer::ui {

class SceneView;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);

  SceneView* sceneView() const { return sceneView_; }
  // The text of the About box (also shown by tests, without a modal dialog).
  static QString aboutText();

 public slots:
  void openDemoCase();
  void showAbout();

 private:
  void createActions();
  void createMenusAndToolbar();

  SceneView* sceneView_ = nullptr;
  QAction* openDemoAction_ = nullptr;
  QAction* resetCameraAction_ = nullptr;
  QAction* quitAction_ = nullptr;
  QAction* aboutAction_ = nullptr;
};

}  // namespace needlesteer::ui
