#pragma once
// The plant of the simulated robot (robot_sim_server.hpp): an engine::Scene built from
// engine::sceneDescription(ModelParameters), whose robot is the simulated robot. Each step puts the
// plant's robot at the pose given and advances the plant by Scene::step()s, one per increment of at
// most kMaxTranslation and kMaxRotation along the way from the pose of its last step (a failed step is
// rolled back by the engine): the foam then follows the same path of the needle whether the server's
// plant thread samples the robot a little early or late (puncture and friction depend on the path,
// not only on where it ends). Its outputs are the markers (the model points in the deformed mesh, with the
// plant's Gaussian noise σ = markers.noise, seed markers.seed) and the needle tip, in the plant's
// frame, which is the robot's frame [m]. Used from one thread: the server's plant thread.
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "needlesteer/engine/closed_loop.hpp"
#include "needlesteer/engine/scene.hpp"

namespace needlesteer::io {

class RobotSimPlant {
 public:
  static engine::Result<std::unique_ptr<RobotSimPlant>> create(const engine::ModelParameters& model);

  // The plant's initial needle base pose: the robot's home with a plant.
  const engine::Pose& needleBase() const { return needleBase_; }
  std::size_t markerCount() const { return scene_->observations().modelPoints().size(); }

  struct Output {
    std::vector<engine::Vec3> markers;  // with noise [m]
    engine::Vec3 tip = engine::Vec3::Zero();
  };
  // The largest robot motion of one plant step: the closed loop's per-command step at 25 mm/s is
  // 0.27 mm (engine::InverseControllerSettings), the robot's per-tick one at 100 Hz 0.25 mm: three
  // increments a tick, about 7 ms of the 10 on this machine.
  static constexpr double kMaxTranslation = 0.1e-3;  // [m]
  static constexpr double kMaxRotation = 1e-3;       // [rad]
  // At most this many increments a call: a plant that fell behind the robot (a loaded machine) catches
  // up with longer increments rather than lagging further behind.
  static constexpr int kMaxIncrements = 10;
  // A robot that moved further than this since the last step has jumped, not moved: the step fails and
  // the plant stays where it was (the server faults the robot after RobotSimOptions::maxPlantFailures
  // such steps in a row).
  static constexpr double kMaxJump = 20e-3;          // [m]
  static constexpr double kMaxJumpRotation = 0.2;    // [rad]

  // Moves the plant's robot to `robot` in steps of at most the increments above; the outputs are
  // those of the last step, and `onIncrement` (if set) gets those of each step before it, so that the
  // markers stream while a long way is followed. On failure the plant stays where its last successful
  // step left it.
  engine::Result<Output> step(const engine::Pose& robot, const std::function<void(const Output&)>& onIncrement = {});
  // Plant steps taken (increments), for the tests.
  std::size_t increments() const { return increments_; }

 private:
  RobotSimPlant(engine::Scene scene, const engine::ModelParameters& model, const engine::Pose& base);

  std::optional<engine::Scene> scene_;
  engine::Pose needleBase_;
  Output output();        // the markers (with noise) and the tip now
  engine::Pose current_;  // the pose of the last successful step
  std::size_t increments_ = 0;
  double sigma_;
  std::mt19937 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
};

}  // namespace needlesteer::io
