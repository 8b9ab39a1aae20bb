#include "needlesteer/io/files/scene_file.hpp"

#include <filesystem>
#include <limits>

#include "needlesteer/io/common/file_text.hpp"

namespace needlesteer::io {

namespace {

using engine::makeError;
using engine::Result;
using engine::Vec3;
using detail::readText;

}  // namespace

// The JSON document itself is read by parseSceneJson, in scene_file_parser.cpp.

engine::Pose SceneFile::robotPoseAt(int step) const {
  const engine::Pose& base = description.needleBase;
  if (push) {
    engine::Pose p = base;
    p.position += static_cast<double>(step) * push->speedPerStep * push->direction;
    return p;
  }
  if (robotSchedule.empty() || step <= 0) return base;
  ScheduledPose previous{0, base};
  for (const ScheduledPose& k : robotSchedule) {
    if (step <= k.step) {
      const double t = static_cast<double>(step - previous.step) / static_cast<double>(k.step - previous.step);
      engine::Pose p;
      p.position = (1.0 - t) * previous.pose.position + t * k.pose.position;
      p.orientation = previous.pose.orientation.slerp(t, k.pose.orientation).normalized();
      return p;
    }
    previous = k;
  }
  return robotSchedule.back().pose;
}

Result<SceneFile> loadSceneFile(const std::string& path) {
  auto text = readText(path);
  if (!text) return makeError(text.error());
  const std::filesystem::path p(path);
  return parseSceneJson(*text, p.parent_path().string(), path);
}

Result<engine::Scene> createScene(const SceneFile& file) {
  auto scene = engine::Scene::create(file.description);
  if (!scene) return makeError(file.sourceName + ": " + scene.error());
  if (file.tissueLoads.size() > 0) scene->setTissueLoads(file.tissueLoads);
  if (file.needleLoads.size() > 0) scene->setNeedleLoads(file.needleLoads);
  if (!file.observations.empty()) scene->setObservations(file.observations);
  return scene;
}

engine::Vec3 reportPosition(const engine::Scene& scene, const SceneFile& file, const ReportPoint& point) {
  switch (point.kind) {
    case ReportPoint::Kind::NeedleTip: return scene.needle().tipPosition();
    case ReportPoint::Kind::NeedleNode: return scene.needle().position(point.index);
    case ReportPoint::Kind::TissueNode: return scene.tissue().positions().col(point.index);
    case ReportPoint::Kind::Marker:
      return file.description.markers[static_cast<size_t>(point.index)].position(scene.tissue().positions());
  }
  return Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
}

}  // namespace needlesteer::io
