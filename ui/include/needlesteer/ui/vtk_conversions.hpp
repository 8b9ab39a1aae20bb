#pragma once
// The project's plain data as VTK data sets, for the 3D view. Everything comes out in LPS millimetres.
#include <Eigen/Core>
#include <vector>
#include <vtkSmartPointer.h>

#include "needlesteer/engine/tet_mesh.hpp"
#include "needlesteer/io/meshing/meshing.hpp"
#include "needlesteer/io/imaging/volume.hpp"

class vtkImageData;
class vtkMatrix4x4;
class vtkPolyData;
class vtkUnstructuredGrid;

namespace needlesteer::ui {

// The voxels on an index grid: spacing as the volume's, origin 0, no direction. Together with
// indexToLpsMatrix() (the vtkProp3D's user matrix) it lies where the volume does, whatever its direction.
// The scalars share the volume's memory (no copy): keep the volume alive as long as the image is used.
vtkSmartPointer<vtkImageData> imageOnIndexGrid(const io::Volume& volume);
// [D | origin] as a 4×4: maps the image above (index · spacing) to LPS mm.
vtkSmartPointer<vtkMatrix4x4> indexToLpsMatrix(const io::Volume& volume);

// Triangles, mm.
vtkSmartPointer<vtkPolyData> surfacePolyData(const io::SurfaceMesh& surface);
// Tetrahedra, nodes converted from metres to mm; one cell scalar per element when values are given
// (values->size() must be tetCount(), else none is attached).
vtkSmartPointer<vtkUnstructuredGrid> tetMeshGrid(const engine::TetMesh& mesh, const std::vector<double>* values);
// One polyline through the points (mm); vertices only when asked for.
vtkSmartPointer<vtkPolyData> polylineData(const std::vector<Eigen::Vector3d>& pointsMm);
vtkSmartPointer<vtkPolyData> pointData(const std::vector<Eigen::Vector3d>& pointsMm);

}  // namespace needlesteer::ui
