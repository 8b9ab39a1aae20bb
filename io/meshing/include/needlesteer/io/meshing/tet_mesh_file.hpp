#pragma once
// Tetrahedral meshes in files: Gmsh ASCII (.msh) and VTK XML unstructured grids (.vtu).
#include <string>

#include "needlesteer/engine/result.hpp"
#include "needlesteer/engine/tet_mesh.hpp"

namespace needlesteer::io {

// Tetrahedral meshes in files. Regions: the distinct element tags (Gmsh physical tag, VTU cell array
// `regionArray`) in increasing order become regions 0, 1, ...; without tags every element is region 0.
// `scale` multiplies the coordinates (0.001 for a file in millimetres). The mesh is validated.
// Gmsh ASCII 2.2 or 4.1: 4-node tetrahedra; lower-dimensional elements (boundary triangles, lines,
// points) are skipped; any other volume element is an error.
engine::Result<engine::TetMesh> readGmshTetMesh(const std::string& path, double scale = 1.0);
// VTK XML unstructured grid: every cell must be a VTK_TETRA. An empty regionArray reads the cell array
// "region" when there is one; a named one must exist.
engine::Result<engine::TetMesh> readVtuTetMesh(const std::string& path, double scale = 1.0,
                                               const std::string& regionArray = "");
// Writes a mesh with VTK's writer (regions as the integer cell array "region").
engine::Status writeVtuTetMesh(const engine::TetMesh& mesh, const std::string& path);

}  // namespace needlesteer::io
