#pragma once
// Scenario files (docs/scenario-format.md): the closed loop of engine/closed_loop.hpp as JSON, SI units.
// The file is flattened to the dotted keys of engine::applyOverride, applied to the built-in scenario
// `paper` ("model" first, to both simulations, then "plant" and "controller"), so every key of the
// command line's --plant/--controller is a path in the file and unknown keys are errors. Each key needs
// its JSON type (a number for tissue.E, not the string "1300"), and "model" takes model keys only.
//
// A simulation's geometry (engine::ModelParameters::geometry, engine/model_geometry.hpp) is the one key
// that is not flattened: "geometry", an object in "model" (one geometry, shared by both simulations),
// "plant" or "controller" (that simulation's, over the model's), gives the mesh (a .msh/.vtu file or
// inline), its supports, the markers and the needle's dimensions and start; null or absent: the paper's
// box of tissue.cells, which a geometry makes unused. Its errors name the file and the JSON pointer of the
// bad value ("case.json: /plant/geometry/markers/3: marker M3 at ... is 10.00 mm from the mesh ...").
// Refused: a mesh of more than 2 000 000 tetrahedra or nodes, a document nested more than 64 levels.
#include <string>

#include "needlesteer/engine/closed_loop.hpp"

namespace needlesteer::io {

// `name` is what errors use (the file name); a geometry's relative mesh file is taken from `baseDir` ("":
// the current directory).
engine::Result<engine::Scenario> parseScenarioJson(const std::string& text, const std::string& name,
                                                   const std::string& baseDir = "");
// Mesh files relative to the file's folder.
engine::Result<engine::Scenario> readScenarioFile(const std::string& path);
// "paper" or a file.
engine::Result<engine::Scenario> loadScenario(const std::string& nameOrPath);

// The whole scenario as a file of this format: every field, both simulations in full ("plant" and
// "controller", no "model"), the trajectory as points, doubles in their shortest form that reads back
// exactly, so parseScenarioJson(toScenarioJson(s)) gives back s field by field. Without an obstacle it
// writes "obstacle": null (the unused center and radius are not kept). Recordings store it as their
// RecordingMetadata::scenarioJson.
// A geometry is written inline (nodes, tets, regions, supports as their indices, markers, needle tip and
// direction, source), under "model" when both simulations share one pointer (it reads back shared),
// else under each side that has one; the mesh and markers read back bit for bit, the needle's base pose
// to rounding (~1e-16 m; the tip and direction are what is written, and a roll of the base about the
// needle's axis is not kept). Without geometries the text is what it was before they existed.
std::string toScenarioJson(const engine::Scenario& scenario);

// A scenario that toScenarioJson wrote for a recording: every field its writer knew is there, so a
// field that is missing predates it and takes the value it had then, not today's default. Written
// before solver.step_length and controller.jacobian_markers existed: full steps (1) and held markers
// (the defaults until 2026-12-13), so that a replay re-simulates the run that was recorded. Without
// "geometry" keys (every recording before they existed) both simulations are the paper's box.
engine::Result<engine::Scenario> parseRecordedScenarioJson(const std::string& text, const std::string& name);

}  // namespace needlesteer::io
