#include "needlesteer/ui/vtk_conversions.hpp"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkPointData.h>
#include <vtkCellData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkShortArray.h>
#include <vtkUnstructuredGrid.h>

#include "needlesteer/io/meshing/meshing.hpp"

namespace needlesteer::ui {

namespace {
constexpr double kMetresToMm = 1000.0;  // the engine's meshes are SI; the views show mm
}

vtkSmartPointer<vtkImageData> imageOnIndexGrid(const io::Volume& volume) {
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(volume.size[0], volume.size[1], volume.size[2]);
  image->SetSpacing(volume.spacing[0], volume.spacing[1], volume.spacing[2]);
  image->SetOrigin(0, 0, 0);
  auto scalars = vtkSmartPointer<vtkShortArray>::New();
  scalars->SetName("HU");
  static_assert(sizeof(io::Voxel) == sizeof(short));
  // save = 1: VTK never frees (nor writes) memory it does not own; the volume owns it.
  scalars->SetArray(const_cast<short*>(volume.voxels.data()), static_cast<vtkIdType>(volume.voxels.size()), 1);
  image->GetPointData()->SetScalars(scalars);
  return image;
}

vtkSmartPointer<vtkMatrix4x4> indexToLpsMatrix(const io::Volume& volume) {
  auto m = vtkSmartPointer<vtkMatrix4x4>::New();
  m->Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m->SetElement(r, c, volume.direction[static_cast<size_t>(3 * r + c)]);
    m->SetElement(r, 3, volume.origin[static_cast<size_t>(r)]);
  }
  return m;
}

vtkSmartPointer<vtkPolyData> surfacePolyData(const io::SurfaceMesh& surface) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(surface.points.size()));
  for (size_t i = 0; i < surface.points.size(); ++i) points->SetPoint(static_cast<vtkIdType>(i), surface.points[i].data());
  auto triangles = vtkSmartPointer<vtkCellArray>::New();
  const auto n = static_cast<int>(surface.points.size());
  for (const auto& t : surface.triangles) {
    if (t[0] < 0 || t[1] < 0 || t[2] < 0 || t[0] >= n || t[1] >= n || t[2] >= n) continue;  // a bad index: skipped
    const vtkIdType ids[3] = {t[0], t[1], t[2]};
    triangles->InsertNextCell(3, ids);
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetPolys(triangles);
  return poly;
}

vtkSmartPointer<vtkUnstructuredGrid> tetMeshGrid(const engine::TetMesh& mesh, const std::vector<double>* values) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(mesh.nodeCount());
  for (int i = 0; i < mesh.nodeCount(); ++i) {
    const engine::Vec3 p = mesh.nodes[static_cast<size_t>(i)] * kMetresToMm;
    points->SetPoint(i, p.x(), p.y(), p.z());
  }
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->SetPoints(points);
  grid->Allocate(mesh.tetCount());
  const bool withValues = values && static_cast<int>(values->size()) == mesh.tetCount();
  auto scalars = vtkSmartPointer<vtkDoubleArray>::New();
  scalars->SetName("value");
  for (int e = 0; e < mesh.tetCount(); ++e) {
    const auto& t = mesh.tets[static_cast<size_t>(e)];
    bool valid = true;
    for (int id : t) valid = valid && id >= 0 && id < mesh.nodeCount();
    if (!valid) continue;
    const vtkIdType ids[4] = {t[0], t[1], t[2], t[3]};
    grid->InsertNextCell(VTK_TETRA, 4, ids);
    if (withValues) scalars->InsertNextValue((*values)[static_cast<size_t>(e)]);
  }
  if (withValues) grid->GetCellData()->SetScalars(scalars);
  return grid;
}

vtkSmartPointer<vtkPolyData> polylineData(const std::vector<Eigen::Vector3d>& pointsMm) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  for (const auto& p : pointsMm) points->InsertNextPoint(p.x(), p.y(), p.z());
  auto lines = vtkSmartPointer<vtkCellArray>::New();
  if (pointsMm.size() >= 2) {
    lines->InsertNextCell(static_cast<vtkIdType>(pointsMm.size()));
    for (size_t i = 0; i < pointsMm.size(); ++i) lines->InsertCellPoint(static_cast<vtkIdType>(i));
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetLines(lines);
  return poly;
}

vtkSmartPointer<vtkPolyData> pointData(const std::vector<Eigen::Vector3d>& pointsMm) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  for (const auto& p : pointsMm) points->InsertNextPoint(p.x(), p.y(), p.z());
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  return poly;
}

}  // namespace needlesteer::ui
