#include "needlesteer/io/devices/robot_simulated_link.hpp"

namespace needlesteer::io {

engine::Result<std::unique_ptr<SimulatedRobotLink>> SimulatedRobotLink::create(RobotSimOptions robot,
                                                                               RobotLinkConfig link) {
  robot.port = 0;
  robot.targetDevice = link.targetDevice;
  robot.poseDevice = link.poseDevice;
  robot.statusDevice = link.statusDevice;
  auto server = RobotSimServer::start(robot);
  if (!server) return engine::Error{server.error()};
  link.host = "127.0.0.1";
  link.port = (*server)->port();
  auto client = IgtlRobotLink::create(link);
  if (!client) return engine::Error{client.error()};
  std::unique_ptr<SimulatedRobotLink> s(new SimulatedRobotLink());
  s->robot_ = std::move(server).value();
  s->link_ = std::move(client).value();
  return s;
}

}  // namespace needlesteer::io
