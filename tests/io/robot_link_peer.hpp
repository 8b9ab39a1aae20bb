#pragma once
// A hand-driven robot on 127.0.0.1 connected to the real IgtlRobotLink: the listener, our side of the
// connection (as the robot), the link, and the events it reported. Every wait is bounded.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <memory>
#include <vector>

#include "igtl_test_support.hpp"
#include "needlesteer/io/devices/igtl_channel.hpp"
#include "needlesteer/io/devices/robot_igtl_link.hpp"

namespace needlesteer::test {

struct LinkPeer {
  std::unique_ptr<io::IgtlListener> listener;
  std::unique_ptr<io::IgtlChannel> robot;  // our side of the connection, as the robot
  std::unique_ptr<io::IgtlRobotLink> link;
  std::vector<io::RobotEvent> events;
  io::RobotLinkConfig config;

  explicit LinkPeer(io::RobotLinkConfig c = {}) : config(c) {
    listener = std::move(io::IgtlListener::listen(0)).value();
    config.port = listener->port();
    link = std::move(io::IgtlRobotLink::create(config)).value();
    EXPECT_TRUE(link->request(io::RobotAction::connect));
    robot = listener->accept(2.0);
    EXPECT_TRUE(robot);
    EXPECT_TRUE(until([&] { return link->state() == io::RobotState::connected; }));
  }
  // Polls the link's events until `done` (false after the timeout).
  bool until(const std::function<bool()>& done, std::chrono::milliseconds t = std::chrono::milliseconds(2000)) {
    return waitFor([&] {
      const bool there = done();  // first: the link publishes a state with its event
      for (auto& e : link->pollEvents()) events.push_back(std::move(e));
      return there;
    }, t);
  }
  void send(const std::vector<std::uint8_t>& bytes) { ASSERT_TRUE(robot->send(bytes)); }
};

}  // namespace needlesteer::test
