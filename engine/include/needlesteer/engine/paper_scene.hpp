#pragma once
// The scene of the paper's experiments (§V, §VI-A) as a SceneDescription: foam 120 × 60 × 10 mm on a
// 25 × 7 × 4-node grid (2592 tetrahedra) fixed along its four corner edges, the 21-gauge needle aimed
// along +x at the middle of the entry face x = 0, and 25 markers on the top face.
#include "needlesteer/engine/scene.hpp"

namespace needlesteer::engine {

struct PaperSceneOptions {
  std::array<int, 3> cells{24, 6, 3};
  double tipGap = 0.5e-3;  // initial distance from the needle tip to the entry face [m]
  Vec3 entryPoint{0.0, 0.030, 0.005};
  int markerRows = 5, markerColumns = 5;
};

SceneDescription paperSceneDescription(const PaperSceneOptions& options = {});

// Nodes on the four vertical corner edges of a box mesh (the foam "fixed at its four corners").
std::vector<int> boxCornerNodes(const TetMesh& mesh);

}  // namespace needlesteer::engine
