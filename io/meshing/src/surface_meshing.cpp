// The tissue's surface from the label image: VTK flying edges, windowed-sinc smoothing, decimation.
#include <vtkCellArray.h>
#include <vtkDecimatePro.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSTLWriter.h>
#include <vtkTriangleFilter.h>
#include <vtkUnsignedCharArray.h>
#include <vtkPointData.h>
#include <vtkWindowedSincPolyDataFilter.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>

#include "needlesteer/io/meshing/meshing.hpp"

namespace needlesteer::io {

namespace {

vtkNew<vtkPolyData> toPolyData(const SurfaceMesh& s) {
  vtkNew<vtkPolyData> pd;
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  for (const auto& p : s.points) pts->InsertNextPoint(p[0], p[1], p[2]);
  vtkNew<vtkCellArray> tris;
  for (const auto& t : s.triangles) {
    const vtkIdType ids[3] = {t[0], t[1], t[2]};
    tris->InsertNextCell(3, ids);
  }
  pd->SetPoints(pts);
  pd->SetPolys(tris);
  return pd;
}

}  // namespace

engine::Result<SurfaceMesh> extractSurface(const LabelImage& im, const SurfaceOptions& o) {
  const std::size_t n = static_cast<std::size_t>(im.size[0]) * im.size[1] * im.size[2];
  if (im.labels.empty() || im.labels.size() != n) {
    return engine::makeError("cannot extract a surface: the label image is empty or its size does not match");
  }
  // Index space padded by one empty voxel (a closed surface), mapped to LPS mm afterwards.
  const int nx = im.size[0] + 2, ny = im.size[1] + 2, nz = im.size[2] + 2;
  vtkNew<vtkImageData> image;
  image->SetDimensions(nx, ny, nz);
  vtkNew<vtkUnsignedCharArray> values;
  values->SetNumberOfTuples(static_cast<vtkIdType>(nx) * ny * nz);
  values->FillValue(0);
  std::size_t inside = 0;
  std::size_t v = 0;
  for (int k = 0; k < im.size[2]; ++k)
    for (int j = 0; j < im.size[1]; ++j)
      for (int i = 0; i < im.size[0]; ++i, ++v) {
        if (std::find(o.labels.begin(), o.labels.end(), im.labels[v]) == o.labels.end()) continue;
        ++inside;
        values->SetValue((i + 1) + static_cast<vtkIdType>(nx) * ((j + 1) + static_cast<vtkIdType>(ny) * (k + 1)), 255);
      }
  if (inside == 0) return engine::makeError("cannot extract a surface: no voxel carries the tissue's labels");
  values->SetName("labels");
  image->GetPointData()->SetScalars(values);

  vtkNew<vtkFlyingEdges3D> fe;
  fe->SetInputData(image);
  fe->SetValue(0, 127.5);
  fe->ComputeNormalsOff();
  fe->ComputeGradientsOff();
  fe->ComputeScalarsOff();
  vtkNew<vtkWindowedSincPolyDataFilter> smooth;
  smooth->SetInputConnection(fe->GetOutputPort());
  smooth->SetNumberOfIterations(o.smoothingIterations);
  smooth->SetPassBand(o.smoothingPassBand);
  smooth->BoundarySmoothingOff();
  smooth->FeatureEdgeSmoothingOff();
  smooth->NonManifoldSmoothingOn();
  smooth->NormalizeCoordinatesOn();
  vtkNew<vtkDecimatePro> decimate;
  decimate->SetInputConnection(smooth->GetOutputPort());
  decimate->SetTargetReduction(std::clamp(o.targetReduction, 0.0, 0.99));
  decimate->PreserveTopologyOn();
  decimate->SplittingOff();
  decimate->BoundaryVertexDeletionOff();
  vtkNew<vtkTriangleFilter> tri;
  tri->SetInputConnection(o.targetReduction > 0 ? decimate->GetOutputPort() : smooth->GetOutputPort());
  tri->Update();
  vtkPolyData* out = tri->GetOutput();

  SurfaceMesh s;
  s.points.reserve(static_cast<std::size_t>(out->GetNumberOfPoints()));
  for (vtkIdType p = 0; p < out->GetNumberOfPoints(); ++p) {
    double x[3];
    out->GetPoint(p, x);
    const std::array<double, 3> idx{x[0] - 1.0, x[1] - 1.0, x[2] - 1.0};
    std::array<double, 3> w = im.origin;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        w[static_cast<std::size_t>(r)] += im.direction[static_cast<std::size_t>(3 * r + c)] *
                                          im.spacing[static_cast<std::size_t>(c)] * idx[static_cast<std::size_t>(c)];
      }
    }
    s.points.push_back(w);
  }
  vtkCellArray* polys = out->GetPolys();
  polys->InitTraversal();
  vtkNew<vtkIdList> ids;
  while (polys->GetNextCell(ids)) {
    if (ids->GetNumberOfIds() != 3) continue;
    s.triangles.push_back({static_cast<int>(ids->GetId(0)), static_cast<int>(ids->GetId(1)),
                           static_cast<int>(ids->GetId(2))});
  }
  if (s.triangles.empty()) return engine::makeError("cannot extract a surface: flying edges found none");
  return s;
}

engine::Status writeSurfaceStl(const SurfaceMesh& s, const std::string& path) {
  auto pd = toPolyData(s);
  vtkNew<vtkSTLWriter> w;
  w->SetFileName(path.c_str());
  w->SetInputData(pd);
  w->SetFileTypeToBinary();
  if (w->Write() != 1) return engine::makeError("cannot write '" + path + "'");
  return {};
}

engine::Status writeSurfaceVtp(const SurfaceMesh& s, const std::string& path) {
  auto pd = toPolyData(s);
  vtkNew<vtkXMLPolyDataWriter> w;
  w->SetFileName(path.c_str());
  w->SetInputData(pd);
  w->SetDataModeToBinary();
  if (w->Write() != 1) return engine::makeError("cannot write '" + path + "'");
  return {};
}

}  // namespace needlesteer::io
