#pragma once
// Scenario files (docs/scenario-format.md): the closed loop of engine/closed_loop.hpp as JSON, SI units.
// The file is flattened to the dotted keys of engine::applyOverride, applied to the built-in scenario
// `paper` ("model" first, to both simulations, then "plant" and "controller"), so every key of the
// command line's --plant/--controller is a path in the file and unknown keys are errors. Each key needs
// its JSON type (a number for tissue.E, not the string "1300"), and "model" takes model keys only.
#include <string>

#include "needlesteer/engine/closed_loop.hpp"

namespace needlesteer::io {

// `name` is what errors use (the file name).
engine::Result<engine::Scenario> parseScenarioJson(const std::string& text, const std::string& name);
engine::Result<engine::Scenario> readScenarioFile(const std::string& path);
// "paper" or a file.
engine::Result<engine::Scenario> loadScenario(const std::string& nameOrPath);

// The whole scenario as a file of this format: every field, both simulations in full ("plant" and
// "controller", no "model"), the trajectory as points, doubles in their shortest form that reads back
// exactly, so parseScenarioJson(toScenarioJson(s)) gives back s field by field. Without an obstacle it
// writes "obstacle": null (the unused center and radius are not kept). Recordings store it as their
// RecordingMetadata::scenarioJson.
std::string toScenarioJson(const engine::Scenario& scenario);

// A scenario that toScenarioJson wrote for a recording: every field its writer knew is there, so a
// field that is missing predates it and takes the value it had then, not today's default. Written
// before solver.step_length and controller.jacobian_markers existed: full steps (1) and held markers
// (the defaults until 2026-12-13), so that a replay re-simulates the run that was recorded.
engine::Result<engine::Scenario> parseRecordedScenarioJson(const std::string& text, const std::string& name);

}  // namespace needlesteer::io
