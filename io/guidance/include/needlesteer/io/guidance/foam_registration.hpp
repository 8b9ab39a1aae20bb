#pragma once
// The foam registered to the tracker, as SlicerIGT's fiducial registration does it: the rigid
// transform modelFromTracker that maps the foam's markers as the tracker sees them (M0, M1, …, in the
// tracker's frame) onto the same markers of the model at rest (the model's, i.e. the CT's, frame), by
// Umeyama's method (calibrateHandEye), with each marker's residual. A residual over the limit refuses
// the registration, naming the marker: a covered, moved or mislabelled marker must not bend the
// model's frame. Needed before a real foam is guided: the tracker's frame is not the model's.
#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "needlesteer/engine/closed_loop.hpp"
#include "needlesteer/engine/result.hpp"

namespace needlesteer::io {

inline constexpr double kFoamRegistrationLimit = 2e-3;  // the largest residual accepted [m]

struct FoamRegistration {
  Eigen::Isometry3d modelFromTracker = Eigen::Isometry3d::Identity();
  std::vector<double> residuals;  // |modelFromTracker · tracker_i − model_i| [m]
  double rms = 0, max = 0;        // [m]
  int worst = -1;                 // index of the largest residual
};

// `tracker` and `model` hold the same markers in the same order (at least 3, not collinear).
engine::Result<FoamRegistration> registerFoam(const std::vector<engine::Vec3>& tracker,
                                              const std::vector<engine::Vec3>& model,
                                              double maxResidual = kFoamRegistrationLimit);

// A real foam's guidance in the model's frame (GuidanceOptions::externalMarkers, robotFromModel):
// the tracker's markers taken through modelFromTracker, and the robot's poses from the model's frame
// through the tracker's (robotFromTracker: the hand–eye calibration's robot ← tracker).
using MarkerSource = std::function<std::optional<std::vector<engine::Vec3>>()>;
class TrackerReceiver;
// The foam's `count` markers as the tracker sees them now, named M0, M1, … (tissueMarkerName), in the
// tracker's frame; nothing when the tracker is stale or one of them is missing. Thread-safe: it owns
// its share of the receiver.
MarkerSource tissueMarkerSource(std::shared_ptr<const TrackerReceiver> tracker, std::size_t count);
MarkerSource markersInModel(MarkerSource trackerMarkers, const Eigen::Isometry3d& modelFromTracker);
Eigen::Isometry3d robotFromModel(const Eigen::Isometry3d& robotFromTracker, const Eigen::Isometry3d& modelFromTracker);

// The model's markers at rest: the observation points of the controller's scene
// (engine::sceneDescription), model frame [m], in the order the tracker names them M0, M1, ….
std::vector<engine::Vec3> restMarkers(const engine::ModelParameters& controller);

}  // namespace needlesteer::io
