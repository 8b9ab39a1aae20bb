#include "needlesteer/io/guidance/foam_registration.hpp"

#include <cstdio>

#include "needlesteer/engine/scene.hpp"
#include "needlesteer/io/camera/hand_eye_calibration.hpp"
#include "needlesteer/io/devices/robot_sim_server.hpp"
#include "needlesteer/io/devices/tracker_receiver.hpp"

namespace needlesteer::io {

engine::Result<FoamRegistration> registerFoam(const std::vector<engine::Vec3>& tracker,
                                              const std::vector<engine::Vec3>& model, double maxResidual) {
  auto fit = calibrateHandEye(tracker, model);  // source (tracker) → target (model)
  if (!fit) {
    const std::string prefix = "hand-eye calibration: ";
    const std::string why = fit.error().rfind(prefix, 0) == 0 ? fit.error().substr(prefix.size()) : fit.error();
    return engine::Error{"foam registration: " + why};
  }
  FoamRegistration r;
  r.modelFromTracker = fit->robotToImage;
  r.residuals = fit->residuals;
  r.rms = fit->rms;
  r.max = fit->max;
  r.worst = fit->worst;
  if (!(r.max <= maxResidual)) {
    char text[240];
    std::snprintf(text, sizeof text,
                  "foam registration refused: marker %s is %.2f mm off after the best rigid fit (limit %.1f mm, "
                  "RMS %.2f mm): is it covered, moved or named wrong?",
                  tissueMarkerName(static_cast<std::size_t>(r.worst)).c_str(), r.max * 1e3, maxResidual * 1e3,
                  r.rms * 1e3);
    return engine::Error{text};
  }
  return r;
}

MarkerSource tissueMarkerSource(std::shared_ptr<const TrackerReceiver> tracker, std::size_t count) {
  return [tracker = std::move(tracker), count]() -> std::optional<std::vector<engine::Vec3>> {
    if (!tracker || tracker->health().stale) return std::nullopt;
    std::vector<engine::Vec3> markers;
    markers.reserve(count);
    for (std::size_t i = 0; i < count; ++i) {
      const auto seen = tracker->marker(tissueMarkerName(i));
      if (!seen) return std::nullopt;
      markers.push_back(seen->position);
    }
    return markers;
  };
}

MarkerSource markersInModel(MarkerSource trackerMarkers, const Eigen::Isometry3d& modelFromTracker) {
  return [source = std::move(trackerMarkers), modelFromTracker]() -> std::optional<std::vector<engine::Vec3>> {
    auto seen = source ? source() : std::nullopt;
    if (seen)
      for (engine::Vec3& p : *seen) p = modelFromTracker * p;
    return seen;
  };
}

Eigen::Isometry3d robotFromModel(const Eigen::Isometry3d& robotFromTracker, const Eigen::Isometry3d& modelFromTracker) {
  return robotFromTracker * modelFromTracker.inverse();
}

std::vector<engine::Vec3> restMarkers(const engine::ModelParameters& controller) {
  const engine::SceneDescription d = engine::sceneDescription(controller);
  const Eigen::Matrix3Xd rest = d.mesh.restPositions();
  std::vector<engine::Vec3> out;
  out.reserve(d.markers.size());
  for (const auto& m : d.markers) out.push_back(m.position(rest));
  return out;
}

}  // namespace needlesteer::io
