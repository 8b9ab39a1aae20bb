#include "needlesteer/engine/paper_scene.hpp"

#include "needlesteer/engine/paper_setup.hpp"

namespace needlesteer::engine {

std::vector<int> boxCornerNodes(const TetMesh& mesh) {
  Eigen::AlignedBox3d box;
  for (const Vec3& p : mesh.nodes) box.extend(p);
  const double tol = 1e-9 * box.diagonal().norm();
  std::vector<int> nodes;
  for (int i = 0; i < mesh.nodeCount(); ++i) {
    const Vec3& p = mesh.nodes[static_cast<size_t>(i)];
    const bool onX = std::abs(p.x() - box.min().x()) < tol || std::abs(p.x() - box.max().x()) < tol;
    const bool onY = std::abs(p.y() - box.min().y()) < tol || std::abs(p.y() - box.max().y()) < tol;
    if (onX && onY) nodes.push_back(i);
  }
  return nodes;
}

SceneDescription paperSceneDescription(const PaperSceneOptions& o) {
  SceneDescription d;
  d.mesh = makeBoxTetMesh(paper::kFoamSize, o.cells);
  d.materials = {{paper::kFoamYoungModulus, paper::kFoamPoissonRatio}};
  d.fixedNodes = boxCornerNodes(d.mesh);
  d.needle.length = paper::kNeedleLength;
  d.needle.outerDiameter = paper::kNeedleOuterDiameter;
  d.needle.innerDiameter = paper::kNeedleInnerDiameter;
  d.needleBase.position = o.entryPoint - Vec3(paper::kNeedleLength + o.tipGap, 0, 0);
  d.needleBase.orientation = Quat::Identity();
  // Markers: a regular grid on the top face, inset from its edges.
  const Vec3 size = paper::kFoamSize;
  for (int r = 0; r < o.markerRows; ++r)
    for (int c = 0; c < o.markerColumns; ++c) {
      const Vec3 p((c + 0.5) * size.x() / o.markerColumns, (r + 0.5) * size.y() / o.markerRows, size.z());
      Eigen::Matrix3Xd x(3, d.mesh.nodeCount());
      for (int i = 0; i < d.mesh.nodeCount(); ++i) x.col(i) = d.mesh.nodes[static_cast<size_t>(i)];
      if (auto e = locatePoint(d.mesh.tets, x, p, 1e-9)) d.markers.push_back(*e);
    }
  return d;
}

}  // namespace needlesteer::engine
