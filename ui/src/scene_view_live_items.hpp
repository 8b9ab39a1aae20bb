#pragma once
// The VTK objects of SceneView's live state (scene_view_live.cpp), kept between frames.
#include <vtkActor.h>
#include <vtkDoubleArray.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkScalarBarActor.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

#include "needlesteer/ui/scene_view.hpp"

namespace needlesteer::ui {

struct SceneView::LiveItems {
  std::size_t nodes = 0, tets = 0;  // of the mesh the grid was built for
  vtkSmartPointer<vtkPoints> points;
  vtkSmartPointer<vtkDoubleArray> stress;  // per tetrahedron [kPa]
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  vtkSmartPointer<vtkActor> foam;
  vtkSmartPointer<vtkScalarBarActor> bar;
  vtkSmartPointer<vtkPoints> needlePoints;
  vtkSmartPointer<vtkPolyData> needleLine;
  vtkSmartPointer<vtkActor> needle;
  vtkSmartPointer<vtkPoints> pathPoints;
  vtkSmartPointer<vtkPolyData> pathLine;
  vtkSmartPointer<vtkActor> path;
  vtkSmartPointer<vtkActor> target;
  double scale = 0;  // [kPa] of the lookup table
};

}  // namespace needlesteer::ui
