// SceneView's live state (Guide and Replay steps): the deformed foam coloured by von Mises stress, the
// needle, the deformed trajectory and the target. The pipelines are built once; each frame moves points
// and changes values in place (Modified()), which VTK re-executes from there.
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataSetSurfaceFilter.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkLookupTable.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkTubeFilter.h>

#include "scene_view_live_items.hpp"

namespace needlesteer::ui {

namespace {

constexpr double kMm = 1000.0;   // the view shows millimetres
constexpr double kKPa = 1e-3;    // stresses shown in kPa
constexpr double kNeedleRadiusMm = 0.5;   // drawn a little thicker than the paper's 1 mm needle's half
constexpr double kPathRadiusMm = 0.35;
constexpr double kTargetRadiusMm = 1.2;

// A polyline of n points whose coordinates change every frame, drawn as a tube.
vtkSmartPointer<vtkActor> tubeActor(vtkSmartPointer<vtkPoints>& points, vtkSmartPointer<vtkPolyData>& line,
                                    double radiusMm, double r, double g, double b) {
  points = vtkSmartPointer<vtkPoints>::New();
  line = vtkSmartPointer<vtkPolyData>::New();
  line->SetPoints(points);
  line->SetLines(vtkSmartPointer<vtkCellArray>::New());
  auto tube = vtkSmartPointer<vtkTubeFilter>::New();
  tube->SetInputData(line);
  tube->SetRadius(radiusMm);
  tube->SetNumberOfSides(10);
  tube->CappingOn();
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputConnection(tube->GetOutputPort());
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(r, g, b);
  actor->PickableOff();
  return actor;
}

// Sets a polyline's points (m → mm); the cell is rebuilt only when the count changes.
void setPolyline(vtkPoints* points, vtkPolyData* line, const std::vector<Eigen::Vector3d>& m) {
  const auto n = static_cast<vtkIdType>(m.size());
  if (points->GetNumberOfPoints() != n) {
    points->SetNumberOfPoints(n);
    auto cells = vtkSmartPointer<vtkCellArray>::New();
    if (n >= 2) {
      cells->InsertNextCell(n);
      for (vtkIdType i = 0; i < n; ++i) cells->InsertCellPoint(i);
    }
    line->SetLines(cells);
  }
  for (vtkIdType i = 0; i < n; ++i) {
    const auto& p = m[static_cast<std::size_t>(i)];
    points->SetPoint(i, p.x() * kMm, p.y() * kMm, p.z() * kMm);
  }
  points->Modified();
  line->Modified();
}

}  // namespace

void SceneView::showLiveState(const engine::TetMesh& rest, const Eigen::Matrix3Xd& positions,
                              const std::vector<double>& vonMises, double stressScale,
                              const std::vector<Eigen::Vector3d>& needle, const std::vector<Eigen::Vector3d>& trajectory,
                              const Eigen::Vector3d& target) {
  const std::size_t nodes = rest.nodes.size(), tets = rest.tets.size();
  if (nodes == 0 || tets == 0 || static_cast<std::size_t>(positions.cols()) != nodes || vonMises.size() != tets) return;
  const bool fresh = !live_ || live_->nodes != nodes || live_->tets != tets;
  if (fresh) {
    clearLiveState();
    live_ = std::make_unique<LiveItems>();
    LiveItems& L = *live_;
    L.nodes = nodes;
    L.tets = tets;
    L.points = vtkSmartPointer<vtkPoints>::New();
    L.points->SetNumberOfPoints(static_cast<vtkIdType>(nodes));
    L.grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
    L.grid->SetPoints(L.points);
    L.grid->Allocate(static_cast<vtkIdType>(tets));
    for (const auto& t : rest.tets) {
      const vtkIdType ids[4] = {t[0], t[1], t[2], t[3]};
      L.grid->InsertNextCell(VTK_TETRA, 4, ids);
    }
    L.stress = vtkSmartPointer<vtkDoubleArray>::New();
    L.stress->SetName("von Mises (kPa)");
    L.stress->SetNumberOfValues(static_cast<vtkIdType>(tets));
    L.grid->GetCellData()->SetScalars(L.stress);
    auto surface = vtkSmartPointer<vtkDataSetSurfaceFilter>::New();
    surface->SetInputData(L.grid);
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputConnection(surface->GetOutputPort());
    auto table = vtkSmartPointer<vtkLookupTable>::New();
    table->SetHueRange(0.667, 0.0);  // blue (no stress) … red (the scale's top)
    table->SetSaturationRange(0.85, 0.85);
    table->SetValueRange(0.95, 0.95);
    table->Build();
    mapper->SetLookupTable(table);
    mapper->SetScalarModeToUseCellData();
    mapper->ScalarVisibilityOn();
    L.foam = vtkSmartPointer<vtkActor>::New();
    L.foam->SetMapper(mapper);
    L.foam->GetProperty()->EdgeVisibilityOn();
    L.foam->GetProperty()->SetEdgeColor(0.2, 0.2, 0.25);
    L.foam->GetProperty()->SetOpacity(0.55);  // the needle inside stays visible
    L.foam->PickableOff();
    L.bar = vtkSmartPointer<vtkScalarBarActor>::New();
    L.bar->SetLookupTable(table);
    L.bar->SetTitle(tr("von Mises (kPa)").toUtf8().constData());
    L.bar->SetNumberOfLabels(5);
    L.bar->SetLabelFormat("%.3g");
    L.bar->SetMaximumWidthInPixels(90);
    L.bar->GetPositionCoordinate()->SetValue(0.88, 0.1);
    L.bar->SetWidth(0.1);
    L.bar->SetHeight(0.8);
    L.needle = tubeActor(L.needlePoints, L.needleLine, kNeedleRadiusMm, 0.85, 0.85, 0.9);
    L.path = tubeActor(L.pathPoints, L.pathLine, kPathRadiusMm, 1.0, 0.78, 0.0);
    auto sphere = vtkSmartPointer<vtkSphereSource>::New();
    sphere->SetRadius(kTargetRadiusMm);
    sphere->SetThetaResolution(16);
    sphere->SetPhiResolution(12);
    auto sphereMapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    sphereMapper->SetInputConnection(sphere->GetOutputPort());
    L.target = vtkSmartPointer<vtkActor>::New();
    L.target->SetMapper(sphereMapper);
    L.target->GetProperty()->SetColor(0.1, 0.9, 0.2);
    L.target->PickableOff();
    for (vtkProp* p : {static_cast<vtkProp*>(L.foam), static_cast<vtkProp*>(L.bar), static_cast<vtkProp*>(L.needle),
                       static_cast<vtkProp*>(L.path), static_cast<vtkProp*>(L.target)})
      renderer_->AddViewProp(p);
  }
  LiveItems& L = *live_;
  for (std::size_t i = 0; i < nodes; ++i) {
    const auto c = positions.col(static_cast<Eigen::Index>(i));
    L.points->SetPoint(static_cast<vtkIdType>(i), c.x() * kMm, c.y() * kMm, c.z() * kMm);
  }
  L.points->Modified();
  for (std::size_t e = 0; e < tets; ++e) L.stress->SetValue(static_cast<vtkIdType>(e), vonMises[e] * kKPa);
  L.stress->Modified();
  L.grid->Modified();
  const double scale = std::max(stressScale * kKPa, 1e-6);
  if (scale != L.scale) {
    L.scale = scale;
    auto* mapper = static_cast<vtkPolyDataMapper*>(L.foam->GetMapper());
    mapper->SetScalarRange(0.0, scale);
    mapper->GetLookupTable()->SetRange(0.0, scale);
  }
  setPolyline(L.needlePoints, L.needleLine, needle);
  setPolyline(L.pathPoints, L.pathLine, trajectory);
  L.target->SetPosition(target.x() * kMm, target.y() * kMm, target.z() * kMm);
  if (fresh && caseEmpty()) {
    resetCamera();
  } else {
    render();
  }
  ++liveFrames_;
}

void SceneView::clearLiveState() {
  if (!live_) return;
  for (vtkProp* p : {static_cast<vtkProp*>(live_->foam), static_cast<vtkProp*>(live_->bar),
                     static_cast<vtkProp*>(live_->needle), static_cast<vtkProp*>(live_->path),
                     static_cast<vtkProp*>(live_->target)})
    renderer_->RemoveViewProp(p);
  live_.reset();
  render();
}

}  // namespace needlesteer::ui
