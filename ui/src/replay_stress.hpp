#pragma once
// MainWindow's private state for the Replay step (main_window_guidance.cpp).
#include <array>
#include <memory>
#include <optional>

#include "needlesteer/engine/corotational_tetra_force_field.hpp"
#include "needlesteer/engine/model_geometry.hpp"
#include "needlesteer/ui/main_window.hpp"

namespace needlesteer::ui {

// A replayed state has node positions, not stresses: the plant's own force field gives them.
struct MainWindow::ReplayStress {
  std::array<int, 3> cells{};
  std::shared_ptr<const engine::ModelGeometry> geometry;  // the plant's own model (none: the box of `cells`)
  double e = 0, nu = 0;
  engine::TetMesh mesh;
  std::optional<engine::CorotationalTetraForceField> field;
  double scale = 0;  // the colour scale's top [Pa]: grows over the replay
};

}  // namespace needlesteer::ui
