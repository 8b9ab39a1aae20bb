// needlesteer-cli robot-sim --port P [--plant [SCENARIO]]: the bundled simulated robot
// (io/robot_sim_server.hpp), an OpenIGTLink server on 127.0.0.1 speaking the robot link's protocol
// (docs/robot-protocol.md), optionally coupled to a plant simulation whose markers it streams as POINT.
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "command.hpp"
#include "needlesteer/io/devices/robot_sim_server.hpp"
#include "needlesteer/io/files/scenario_file.hpp"

namespace needlesteer::cli {

namespace {

volatile std::sig_atomic_t gStop = 0;
extern "C" void onSignal(int) { gStop = 1; }

// A finite number > 0 (or ≥ 0 with allowZero) from an option, or the usage message.
std::optional<double> positive(const ParsedArgs& args, const std::string& name, double fallback, std::string& error,
                               bool allowZero = false) {
  const auto v = args.value(name);
  if (!v) return fallback;
  std::size_t used = 0;
  double x = 0;
  try {
    x = std::stod(*v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != v->size() || !std::isfinite(x) || x < 0 || (!allowZero && x == 0)) {
    error = "--" + name + " needs a number " + (allowZero ? ">= 0" : "> 0") + ", got '" + *v + "'";
    return std::nullopt;
  }
  return x;
}

}  // namespace

Command robotSimCommand() {
  Command c;
  c.name = "robot-sim";
  c.summary = "run the simulated robot: an OpenIGTLink server on 127.0.0.1 (CMD_/ACK_, TRANSFORM, STATUS, POINT)";
  c.usage = "--port P [--plant [SCENARIO]]";
  c.options = {{"port", true, false, "TCP port on 127.0.0.1 (0: a free one, printed)", "P"},
               {"velocity", true, false, "speed limit of its motion in mm/s (default 25)", "MM_S"},
               {"rate", true, false, "motion steps and pose messages per second (default 100)", "HZ"},
               {"duration", true, false, "exit after this many seconds (default: until interrupted)", "S"},
               {"plant", false, false,
                "couple it to the plant of SCENARIO (the built-in 'paper', the default, or a scenario JSON "
                "file): the robot frame is the plant's (mm), it starts at the plant's needle base and streams "
                "the plant's markers M0.. and NeedleTip as POINT"},
               {"marker-device", true, false, "device name of the markers' POINT (default TissueMarkers)", "NAME"},
               {"json", false, false, "print a JSON summary at exit"}};
  c.maxPositional = 1;
  c.run = [](const ParsedArgs& args) {
    const auto portText = args.value("port");
    if (!portText) return usageError("robot-sim", "--port P is required (0 for a free port)");
    std::size_t used = 0;
    long port = -1;
    try {
      port = std::stol(*portText, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != portText->size() || port < 0 || port > 65535) {
      return usageError("robot-sim", "--port needs an integer 0 to 65535, got '" + *portText + "'");
    }
    std::string error;
    const auto velocity = positive(args, "velocity", 25.0, error);
    const auto rate = velocity ? positive(args, "rate", 100.0, error) : std::nullopt;
    const auto duration = rate ? positive(args, "duration", 0.0, error, true) : std::nullopt;
    if (!duration) return usageError("robot-sim", error);
    io::RobotSimOptions options;
    options.port = static_cast<std::uint16_t>(port);
    options.maxSpeed = *velocity * 1e-3;
    options.rate = *rate;
    const bool withPlant = args.has("plant");
    if (!withPlant && !args.positional().empty()) {
      return usageError("robot-sim", "a scenario ('" + args.positional().front() + "') needs --plant");
    }
    if (!withPlant && args.has("marker-device")) return usageError("robot-sim", "--marker-device needs --plant");
    std::string scenarioName;
    if (withPlant) {
      scenarioName = args.positional().empty() ? "paper" : args.positional().front();
      auto scenario = io::loadScenario(scenarioName);
      if (!scenario) return commandFailure("robot-sim", scenario.error());
      options.plant = scenario->plant;
      if (auto d = args.value("marker-device")) options.markerDevice = *d;
    }
    if (auto s = io::validate(options); !s) return usageError("robot-sim", s.error());
    auto server = io::RobotSimServer::start(options);
    if (!server) return commandFailure("robot-sim", server.error());
    std::cout << "robot-sim: listening on 127.0.0.1:" << (*server)->port() << " (" << *velocity << " mm/s, " << *rate
              << " Hz)";
    if (withPlant) {
      const engine::Vec3 home = (*server)->pose().position * 1e3;  // a value, not an Eigen expression of a temporary
      std::cout << ", plant of scenario '" << scenarioName << "' (markers as POINT " << options.markerDevice
                << ", needle base at " << home.x() << ", " << home.y() << ", " << home.z() << " mm)";
    }
    std::cout << std::endl;
    gStop = 0;
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    const auto start = std::chrono::steady_clock::now();
    const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    while (gStop == 0 && (*duration == 0 || elapsed() < *duration)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    (*server)->stop();
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    const auto& s = **server;
    if (args.has("json")) {
      nlohmann::json j;
      j["port"] = s.port();
      j["seconds"] = elapsed();
      j["poses_sent"] = s.posesSent();
      j["targets_received"] = s.targetsReceived();
      j["commands"] = s.commands();
      j["rejected_messages"] = s.rejectedMessages();
      j["phase"] = s.phase();
      j["refused_commands"] = s.refusedCommands();
      j["ignored_targets"] = s.ignoredTargets();
      j["refused_connections"] = s.refusedConnections();
      if (s.hasPlant()) {
        j["plant_steps"] = s.plantSteps();
        j["plant_failures"] = s.plantFailures();
        if (!s.plantError().empty()) j["plant_error"] = s.plantError();
      }
      std::cout << jsonText(j, 2) << '\n';
    } else {
      std::cout << "robot-sim: stopped after " << elapsed() << " s: " << s.posesSent() << " poses sent, "
                << s.targetsReceived() << " targets and " << s.commands().size() << " commands received, "
                << s.rejectedMessages() << " messages rejected";
      if (s.hasPlant()) std::cout << ", " << s.plantSteps() << " plant steps (" << s.plantFailures() << " failed)";
      std::cout << '\n';
    }
    return kExitOk;
  };
  return c;
}

}  // namespace needlesteer::cli
