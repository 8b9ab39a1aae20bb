#pragma once
// The simulated implementation of RobotLink (DESIGN.md: real, simulated, replay behind one
// interface): the bundled simulated robot runs in-process on a free port of 127.0.0.1 and the real
// OpenIGTLink link talks to it. The GUI and the demo get a robot without any hardware or second
// process, through exactly the code path a real robot uses.
#include <memory>

#include "needlesteer/io/devices/robot_igtl_link.hpp"
#include "needlesteer/io/devices/robot_sim_server.hpp"

namespace needlesteer::io {

class SimulatedRobotLink final : public RobotLink {
 public:
  // The link's host and port are set to the simulated robot's; its device names are given to the robot.
  static engine::Result<std::unique_ptr<SimulatedRobotLink>> create(RobotSimOptions robot = {},
                                                                    RobotLinkConfig link = {});
  engine::Status request(RobotAction action) override { return link_->request(action); }
  engine::Status sendTarget(const engine::Pose& target) override { return link_->sendTarget(target); }
  RobotState state() const override { return link_->state(); }
  std::optional<engine::Pose> lastPose() const override { return link_->lastPose(); }
  std::vector<RobotEvent> pollEvents() override { return link_->pollEvents(); }
  void setEventTap(std::function<void(const RobotEvent&)> tap) override { link_->setEventTap(std::move(tap)); }

  RobotSimServer& robot() { return *robot_; }
  IgtlRobotLink& link() { return *link_; }

 private:
  SimulatedRobotLink() = default;
  std::unique_ptr<RobotSimServer> robot_;  // declared first: destroyed after the link that talks to it
  std::unique_ptr<IgtlRobotLink> link_;
};

}  // namespace needlesteer::io
