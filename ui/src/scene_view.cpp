#include "needlesteer/ui/scene_view.hpp"

#include <QVBoxLayout>
#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkAxesActor.h>
#include <vtkCamera.h>
#include <vtkCubeSource.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkLineSource.h>
#include <vtkOrientationMarkerWidget.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkTubeFilter.h>
#include <vtkWindowToImageFilter.h>

#include "needlesteer/engine/paper_setup.hpp"

namespace needlesteer::ui {

namespace {
constexpr double kMm = 1000.0;  // the views show millimetres; the engine works in metres
}

SceneView::SceneView(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  vtkWidget_ = new QVTKOpenGLNativeWidget(this);
  renderWindow_ = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  vtkWidget_->setRenderWindow(renderWindow_);
  renderer_ = vtkSmartPointer<vtkRenderer>::New();
  renderer_->GradientBackgroundOn();
  renderer_->SetBackground(0.10, 0.12, 0.16);
  renderer_->SetBackground2(0.32, 0.36, 0.44);
  renderWindow_->AddRenderer(renderer_);
  layout->addWidget(vtkWidget_);

  axes_ = vtkSmartPointer<vtkOrientationMarkerWidget>::New();
  axes_->SetOrientationMarker(vtkSmartPointer<vtkAxesActor>::New());
  axes_->SetInteractor(renderWindow_->GetInteractor());
  axes_->SetViewport(0.0, 0.0, 0.18, 0.18);
  axes_->SetEnabled(1);
  axes_->InteractiveOff();
}

SceneView::~SceneView() = default;

vtkRenderer* SceneView::renderer() const { return renderer_; }

void SceneView::showDemoScene() {
  namespace paper = engine::paper;
  renderer_->RemoveAllViewProps();

  // Foam block, its corner at the origin, as the paper's set-up (§V-3).
  auto foam = vtkSmartPointer<vtkCubeSource>::New();
  const engine::Vec3 size = paper::kFoamSize * kMm;
  foam->SetBounds(0, size.x(), 0, size.y(), 0, size.z());
  auto foamMapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  foamMapper->SetInputConnection(foam->GetOutputPort());
  auto foamActor = vtkSmartPointer<vtkActor>::New();
  foamActor->SetMapper(foamMapper);
  foamActor->GetProperty()->SetColor(0.95, 0.79, 0.30);
  foamActor->GetProperty()->SetOpacity(0.85);
  renderer_->AddActor(foamActor);

  // The needle, straight, its tip at the middle of the foam's entry face, pointing along +x.
  auto needle = vtkSmartPointer<vtkLineSource>::New();
  const double y = size.y() / 2, z = size.z() / 2;
  needle->SetPoint1(-paper::kNeedleLength * kMm, y, z);
  needle->SetPoint2(0.0, y, z);
  auto tube = vtkSmartPointer<vtkTubeFilter>::New();
  tube->SetInputConnection(needle->GetOutputPort());
  // Drawn 4× thicker than the 0.82 mm needle so it stays visible at the block's scale.
  tube->SetRadius(2.0 * paper::kNeedleOuterDiameter * kMm);
  tube->SetNumberOfSides(16);
  auto needleMapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  needleMapper->SetInputConnection(tube->GetOutputPort());
  auto needleActor = vtkSmartPointer<vtkActor>::New();
  needleActor->SetMapper(needleMapper);
  needleActor->GetProperty()->SetColor(0.30, 0.34, 0.38);
  needleActor->GetProperty()->SetSpecular(0.6);
  renderer_->AddActor(needleActor);

  resetCamera();
}

void SceneView::resetCamera() {
  vtkCamera* camera = renderer_->GetActiveCamera();
  camera->SetPosition(-0.45, -1.0, 1.1);
  camera->SetFocalPoint(0, 0, 0);
  camera->SetViewUp(0, 0, 1);
  renderer_->ResetCamera();
  camera->Zoom(1.3);
  renderer_->ResetCameraClippingRange();
  renderWindow_->Render();
}

QImage SceneView::grabFrame() {
  renderWindow_->Render();
  auto grab = vtkSmartPointer<vtkWindowToImageFilter>::New();
  grab->SetInput(renderWindow_);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();
  vtkImageData* image = grab->GetOutput();
  int dims[3];
  image->GetDimensions(dims);
  QImage frame(dims[0], dims[1], QImage::Format_RGB888);
  const auto* src = static_cast<const unsigned char*>(image->GetScalarPointer());
  // VTK's rows go bottom-up; Qt's go top-down.
  for (int row = 0; row < dims[1]; ++row) {
    std::copy_n(src + static_cast<size_t>(row) * dims[0] * 3, dims[0] * 3, frame.scanLine(dims[1] - 1 - row));
  }
  return frame;
}

}  // namespace needlesteer::ui
