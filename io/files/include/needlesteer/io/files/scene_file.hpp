#pragma once
// Scene files: a JSON description of a forward simulation (mesh, materials, supports, needle, every
// constraint parameter, loads, a robot schedule, the points to report), so that anyone can run and
// check the engine without writing C++. The format is documented in docs/scene-format.md.
//
// Every error names the file and the JSON path of the bad value ("scene.json: /needle/outer_diameter:
// must be > 0, got -1"), the line and column of malformed JSON, and the element of a bad mesh.
#include <optional>
#include <string>
#include <vector>

#include "needlesteer/engine/result.hpp"
#include "needlesteer/engine/scene.hpp"

namespace needlesteer::io {

// The robot's end-effector pose during one step (steps are counted from 1).
struct ScheduledPose {
  int step = 1;
  engine::Pose pose;
};

// A constant-velocity push: during step k the robot holds the needle base pose moved by
// k × speedPerStep along direction (a unit vector); the orientation stays the base's.
struct RobotPush {
  engine::Vec3 direction = engine::Vec3::UnitX();
  double speedPerStep = 0.0;  // [m per step]
};

// A point whose final position is reported.
struct ReportPoint {
  enum class Kind { NeedleTip, NeedleNode, TissueNode, Marker };
  Kind kind = Kind::NeedleTip;
  int index = 0;     // node or marker index (unused for the tip)
  std::string name;  // as written in the file: "needle_tip", "needle_node:K", "tissue_node:K", "marker:K"
};

// The most steps a scene runs (its "steps", `solve --steps`): hours of simulation; 2147483647 was
// accepted and ran until killed.
inline constexpr int kMaxSceneSteps = 1000000;

struct SceneFile {
  std::string sourceName;  // the name errors use (the file name)
  engine::SceneDescription description;
  // Keyframes, strictly increasing in step: linear interpolation of the position and spherical of the
  // orientation between them, from the needle base pose at step 0; the last is held after it.
  // Empty (and no push): the robot holds the needle base pose.
  std::vector<ScheduledPose> robotSchedule;
  std::optional<RobotPush> push;  // exclusive with robotSchedule
  int steps = 1;
  Eigen::VectorXd tissueLoads;  // 3 per tissue node [N], for Scene::setTissueLoads; empty: none
  Eigen::VectorXd needleLoads;  // 6 per needle node [N, N·m], for Scene::setNeedleLoads; empty: none
  std::vector<engine::Vec3> observations;  // observed marker positions [m]; empty: none
  std::vector<ReportPoint> report;

  // The robot pose to set before running step `step` (1-based; 0 gives the needle base pose).
  engine::Pose robotPoseAt(int step) const;
};

// Reads and checks a scene file; mesh files it names are resolved relative to its folder.
engine::Result<SceneFile> loadSceneFile(const std::string& path);
// The same from text: baseDir resolves relative mesh paths, sourceName prefixes every message.
engine::Result<SceneFile> parseSceneJson(const std::string& text, const std::string& baseDir,
                                         const std::string& sourceName);

// The Scene of a file, with its loads and observations set and the robot at the needle base pose.
engine::Result<engine::Scene> createScene(const SceneFile& file);
// Current position of a reported point [m] (its index was checked when the file was read).
engine::Vec3 reportPosition(const engine::Scene& scene, const SceneFile& file, const ReportPoint& point);

}  // namespace needlesteer::io
