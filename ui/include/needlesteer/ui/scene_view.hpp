#pragma once
// The 3D view: a VTK render window inside a Qt widget, with the items of the current scene.
#include <QImage>
#include <QWidget>
#include <vtkSmartPointer.h>

class QVTKOpenGLNativeWidget;
class vtkGenericOpenGLRenderWindow;
class vtkRenderer;
class vtkOrientationMarkerWidget;

namespace needlesteer::ui {

class SceneView : public QWidget {
  Q_OBJECT
 public:
  explicit SceneView(QWidget* parent = nullptr);
  ~SceneView() override;

  // Shows the foam block (sizes in metres, drawn in millimetres) and a straight needle in front of it.
  void showDemoScene();
  void resetCamera();
  // Renders now and returns the frame exactly as shown (used for screenshots and GUI tests).
  QImage grabFrame();
  vtkRenderer* renderer() const;

 private:
  QVTKOpenGLNativeWidget* vtkWidget_ = nullptr;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> renderWindow_;
  vtkSmartPointer<vtkRenderer> renderer_;
  vtkSmartPointer<vtkOrientationMarkerWidget> axes_;
};

}  // namespace needlesteer::ui
