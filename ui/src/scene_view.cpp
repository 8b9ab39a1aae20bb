#include "needlesteer/ui/scene_view.hpp"

#include <QEvent>
#include <QMouseEvent>
#include <QVBoxLayout>
#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkAxesActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellPicker.h>
#include <vtkCellData.h>
#include <vtkColorTransferFunction.h>
#include <vtkCubeSource.h>
#include <vtkDataSetSurfaceFilter.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGlyph3DMapper.h>
#include <vtkImageData.h>
#include <vtkLineSource.h>
#include <vtkLookupTable.h>
#include <vtkMatrix4x4.h>
#include <vtkOrientationMarkerWidget.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkSmartVolumeMapper.h>
#include <vtkSphereSource.h>
#include <vtkTubeFilter.h>
#include <vtkUnstructuredGrid.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>
#include <vtkWindowToImageFilter.h>
#include <algorithm>

#include "needlesteer/engine/paper_setup.hpp"
#include "needlesteer/ui/view_sampling.hpp"
#include "scene_view_live_items.hpp"
#include "needlesteer/ui/vtk_conversions.hpp"

namespace needlesteer::ui {

namespace {

constexpr double kMm = 1000.0;  // the views show millimetres; the engine works in metres
constexpr double kCrosshairHalfLengthMm = 30.0;  // without a volume to span

void setColour(vtkActor* actor, const QColor& colour) {
  actor->GetProperty()->SetColor(colour.redF(), colour.greenF(), colour.blueF());
}

// Spheres of one radius at the points, one colour.
vtkSmartPointer<vtkActor> sphereActor(const std::vector<Eigen::Vector3d>& mm, double radius, const QColor& colour) {
  auto sphere = vtkSmartPointer<vtkSphereSource>::New();
  sphere->SetRadius(radius);
  sphere->SetThetaResolution(16);
  sphere->SetPhiResolution(12);
  auto mapper = vtkSmartPointer<vtkGlyph3DMapper>::New();
  mapper->SetInputData(pointData(mm));
  mapper->SetSourceConnection(sphere->GetOutputPort());
  mapper->ScalingOff();
  mapper->ScalarVisibilityOff();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  setColour(actor, colour);
  actor->PickableOff();  // placement picks the foam, never a marker or control point in front of it
  return actor;
}

}  // namespace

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
  vtkWidget_->installEventFilter(this);
}

SceneView::~SceneView() = default;

vtkRenderer* SceneView::renderer() const { return renderer_; }

vtkVolume* SceneView::volumeProp() const { return volume_; }

void SceneView::render() { renderWindow_->Render(); }

QWidget* SceneView::renderWidget() const { return vtkWidget_; }

void SceneView::setPlacementEnabled(bool enabled) { placement_ = enabled; }

std::optional<Eigen::Vector3d> SceneView::pickAt(double displayX, double displayY) const {
  auto picker = vtkSmartPointer<vtkCellPicker>::New();
  picker->PickFromListOn();
  for (const auto& [name, prop] : surfaces_) picker->AddPickList(prop);
  if (tetMesh_) picker->AddPickList(tetMesh_);
  if (volume_) picker->AddPickList(volume_);
  for (const auto& prop : demo_) picker->AddPickList(prop);
  if (!picker->Pick(displayX, displayY, 0.0, renderer_)) return std::nullopt;
  Eigen::Vector3d p;
  picker->GetPickPosition(p.data());
  if (!p.allFinite()) return std::nullopt;
  return p;  // the scene is drawn in LPS mm
}

// In placement mode a left click (press and release without a drag) places a point; a left drag still turns
// the camera, so the user can look around without leaving placement.
bool SceneView::eventFilter(QObject* watched, QEvent* event) {
  if (watched != vtkWidget_ || !placement_) return QWidget::eventFilter(watched, event);
  const auto type = event->type();
  if (type != QEvent::MouseButtonPress && type != QEvent::MouseButtonRelease) return QWidget::eventFilter(watched, event);
  const auto* mouse = static_cast<QMouseEvent*>(event);
  if (mouse->button() != Qt::LeftButton) return QWidget::eventFilter(watched, event);
  if (type == QEvent::MouseButtonPress) {
    pressPos_ = mouse->localPos();
    pressed_ = true;
  } else if (pressed_) {
    pressed_ = false;
    constexpr double kClickSlopPx = 3.0;  // more than this between press and release is a drag
    if ((mouse->localPos() - pressPos_).manhattanLength() <= kClickSlopPx) {
      // Qt: logical pixels, y down; VTK: device pixels, y up (as QVTKInteractorAdapter converts them).
      const double ratio = vtkWidget_->devicePixelRatioF();
      const int* size = renderWindow_->GetSize();
      const double x = mouse->localPos().x() * ratio;
      const double y = size[1] - mouse->localPos().y() * ratio - 1.0;
      if (const auto p = pickAt(x, y)) emit pointClicked(*p);
    }
  }
  return QWidget::eventFilter(watched, event);  // VTK sees the click too: without a drag it moves nothing
}

bool SceneView::caseEmpty() const {
  return !volume_ && surfaces_.empty() && !tetMesh_ && !markers_ && !trajectory_ && !controlPoints_ && demo_.empty();
}

// Replaces the prop in a slot (either may be null).
void SceneView::setProp(vtkSmartPointer<vtkProp>& slot, vtkSmartPointer<vtkProp> prop) {
  if (slot) renderer_->RemoveViewProp(slot);
  slot = std::move(prop);
  if (slot) renderer_->AddViewProp(slot);
}

void SceneView::clearCase() {
  clearLiveState();
  if (volume_) renderer_->RemoveViewProp(volume_);
  volume_ = nullptr;
  volumeData_.reset();
  for (auto& [name, prop] : surfaces_) renderer_->RemoveViewProp(prop);
  surfaces_.clear();
  setProp(tetMesh_, nullptr);
  if (scalarBar_) renderer_->RemoveViewProp(scalarBar_);
  scalarBar_ = nullptr;
  setProp(markers_, nullptr);
  setProp(supports_, nullptr);
  setProp(trajectory_, nullptr);
  setProp(controlPoints_, nullptr);
  setProp(crosshair_, nullptr);
  for (auto& prop : demo_) renderer_->RemoveViewProp(prop);
  demo_.clear();
  render();
}

void SceneView::showDemoScene() {
  namespace paper = engine::paper;
  clearCase();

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
  demo_.push_back(foamActor);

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
  needleActor->PickableOff();
  renderer_->AddActor(needleActor);
  demo_.push_back(needleActor);

  resetCamera();
}

void SceneView::showVolume(std::shared_ptr<const io::Volume> volume) {
  const bool wasEmpty = caseEmpty();
  if (volume_) renderer_->RemoveViewProp(volume_);
  volume_ = nullptr;
  volumeData_ = std::move(volume);
  if (!volumeData_ || volumeData_->empty()) {
    volumeData_.reset();
    render();
    return;
  }
  auto mapper = vtkSmartPointer<vtkSmartVolumeMapper>::New();
  mapper->SetInputData(imageOnIndexGrid(*volumeData_));
  mapper->SetBlendModeToComposite();

  // HU → colour and opacity, per unit length of ray (scalar opacity unit distance 1 mm).
  auto colour = vtkSmartPointer<vtkColorTransferFunction>::New();
  colour->AddRGBPoint(-1024, 0.0, 0.0, 0.0);
  colour->AddRGBPoint(-900, 0.85, 0.65, 0.25);   // light foams
  colour->AddRGBPoint(-700, 0.95, 0.79, 0.30);
  colour->AddRGBPoint(-100, 0.85, 0.55, 0.45);   // fat / soft tissue
  colour->AddRGBPoint(100, 0.90, 0.45, 0.40);
  colour->AddRGBPoint(400, 1.0, 0.95, 0.85);     // bone, markers, metal
  colour->AddRGBPoint(3071, 1.0, 1.0, 1.0);
  auto opacity = vtkSmartPointer<vtkPiecewiseFunction>::New();
  opacity->AddPoint(-1024, 0.0);
  opacity->AddPoint(-930, 0.0);   // air and noise around it stay clear
  opacity->AddPoint(-880, 0.02);  // foam: faint, so what is inside shows through
  opacity->AddPoint(-500, 0.05);
  opacity->AddPoint(0, 0.15);
  opacity->AddPoint(400, 0.6);
  opacity->AddPoint(3071, 0.9);
  auto property = vtkSmartPointer<vtkVolumeProperty>::New();
  property->SetColor(colour);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(1.0);
  property->SetInterpolationTypeToLinear();
  property->ShadeOff();

  volume_ = vtkSmartPointer<vtkVolume>::New();
  volume_->SetMapper(mapper);
  volume_->SetProperty(property);
  volume_->SetUserMatrix(indexToLpsMatrix(*volumeData_));  // index grid → LPS mm, any direction
  renderer_->AddViewProp(volume_);
  if (wasEmpty) {
    resetCamera();
  } else {
    render();
  }
}

void SceneView::showSurface(const io::SurfaceMesh& surface, QColor colour, double opacity, const QString& name) {
  const bool wasEmpty = caseEmpty();
  removeSurface(name);
  auto normals = vtkSmartPointer<vtkPolyDataNormals>::New();
  normals->SetInputData(surfacePolyData(surface));
  normals->SplittingOff();
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputConnection(normals->GetOutputPort());
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  setColour(actor, colour);
  actor->GetProperty()->SetOpacity(std::clamp(opacity, 0.0, 1.0));
  surfaces_[name] = actor;
  renderer_->AddViewProp(actor);
  if (wasEmpty) {
    resetCamera();
  } else {
    render();
  }
}

void SceneView::removeSurface(const QString& name) {
  const auto it = surfaces_.find(name);
  if (it == surfaces_.end()) return;
  renderer_->RemoveViewProp(it->second);
  surfaces_.erase(it);
  render();
}

void SceneView::showTetMesh(const engine::TetMesh& mesh, const std::vector<double>* perElementValue,
                            const QString& valueName) {
  const bool wasEmpty = caseEmpty();
  if (scalarBar_) renderer_->RemoveViewProp(scalarBar_);
  scalarBar_ = nullptr;
  if (mesh.tetCount() == 0) {
    setProp(tetMesh_, nullptr);
    render();
    return;
  }
  auto grid = tetMeshGrid(mesh, perElementValue);
  // The outer faces keep their element's value: the surface filter passes cell data on.
  auto surface = vtkSmartPointer<vtkDataSetSurfaceFilter>::New();
  surface->SetInputData(grid);
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputConnection(surface->GetOutputPort());
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->EdgeVisibilityOn();
  actor->GetProperty()->SetEdgeColor(0.15, 0.15, 0.15);
  const bool withValues = grid->GetCellData()->GetScalars() != nullptr;
  if (withValues) {
    double range[2];
    grid->GetCellData()->GetScalars()->GetRange(range);
    if (range[1] <= range[0]) range[1] = range[0] + 1.0;
    auto table = vtkSmartPointer<vtkLookupTable>::New();
    table->SetHueRange(0.0, 0.33);  // red (lowest, worst for dihedral angles) … green
    table->SetSaturationRange(0.9, 0.9);
    table->SetValueRange(0.95, 0.95);
    table->SetTableRange(range);
    table->Build();
    mapper->SetLookupTable(table);
    mapper->SetScalarModeToUseCellData();
    mapper->SetScalarRange(range);
    mapper->ScalarVisibilityOn();
    scalarBar_ = vtkSmartPointer<vtkScalarBarActor>::New();
    scalarBar_->SetLookupTable(table);
    scalarBar_->SetTitle(valueName.toUtf8().constData());
    scalarBar_->SetNumberOfLabels(5);
    scalarBar_->SetLabelFormat("%.4g");
    scalarBar_->SetMaximumWidthInPixels(90);
    scalarBar_->GetPositionCoordinate()->SetValue(0.88, 0.1);
    scalarBar_->SetWidth(0.1);
    scalarBar_->SetHeight(0.8);
    renderer_->AddViewProp(scalarBar_);
  } else {
    mapper->ScalarVisibilityOff();
    actor->GetProperty()->SetColor(0.95, 0.79, 0.30);
  }
  setProp(tetMesh_, actor);
  if (wasEmpty) {
    resetCamera();
  } else {
    render();
  }
}

void SceneView::showMarkers(const std::vector<Eigen::Vector3d>& mm) {
  setProp(markers_, mm.empty() ? nullptr : sphereActor(mm, kMarkerRadiusMm, labelColour(io::kLabelMarker)));
  render();
}

void SceneView::showSupports(const std::vector<Eigen::Vector3d>& mm) {
  setProp(supports_, mm.empty() ? nullptr : sphereActor(mm, kSupportRadiusMm, kSupportColour));
  render();
}

void SceneView::showTrajectory(const std::vector<Eigen::Vector3d>& mm, const std::vector<Eigen::Vector3d>& controlPointsMm) {
  if (mm.size() >= 2) {
    auto tube = vtkSmartPointer<vtkTubeFilter>::New();
    tube->SetInputData(polylineData(mm));
    tube->SetRadius(kTrajectoryRadiusMm);
    tube->SetNumberOfSides(12);
    tube->CappingOn();
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputConnection(tube->GetOutputPort());
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    setColour(actor, kTrajectoryColour);
    // Flat colour: the trajectory keeps its colour whatever the lighting, so it reads at a glance.
    actor->GetProperty()->SetAmbient(0.6);
    actor->GetProperty()->SetDiffuse(0.4);
    actor->PickableOff();
    setProp(trajectory_, actor);
  } else {
    setProp(trajectory_, nullptr);
  }
  setProp(controlPoints_, controlPointsMm.empty() ? nullptr
                                                   : sphereActor(controlPointsMm, kControlPointRadiusMm, kControlPointColour));
  render();
}

void SceneView::setCrosshair(const Eigen::Vector3d& mm) {
  if (!mm.allFinite()) return;
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a) lo[a] = mm[a] - kCrosshairHalfLengthMm, hi[a] = mm[a] + kCrosshairHalfLengthMm;
  if (volume_) {
    double bounds[6];
    volume_->GetBounds(bounds);
    for (int a = 0; a < 3; ++a) lo[a] = bounds[2 * a], hi[a] = bounds[2 * a + 1];
  }
  auto lines = vtkSmartPointer<vtkPolyData>::New();
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  auto vertices = vtkSmartPointer<vtkPoints>::New();
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d p0 = mm, p1 = mm;
    p0[a] = lo[a];
    p1[a] = hi[a];
    const vtkIdType ids[2] = {vertices->InsertNextPoint(p0.data()), vertices->InsertNextPoint(p1.data())};
    cells->InsertNextCell(2, ids);
  }
  lines->SetPoints(vertices);
  lines->SetLines(cells);
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputData(lines);
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  setColour(actor, kCrosshairColour);
  actor->GetProperty()->SetLineWidth(1.5);
  actor->GetProperty()->LightingOff();
  actor->PickableOff();
  setProp(crosshair_, actor);
  render();
}

void SceneView::resetCamera() {
  vtkCamera* camera = renderer_->GetActiveCamera();
  // Seen from the patient's front-right and above (LPS: −x right, −y anterior, +z superior).
  camera->SetPosition(-0.45, -1.0, 1.1);
  camera->SetFocalPoint(0, 0, 0);
  camera->SetViewUp(0, 0, 1);
  // The bounding sphere fits the view whatever its aspect ratio: the whole scene shows, none of it cut.
  renderer_->ResetCamera();
  renderer_->ResetCameraClippingRange();
  render();
}

QImage SceneView::grabFrame() {
  render();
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
