#pragma once
// A planned case as the engine's closed-loop scenario: the paper's foam and needle (§VI-A) with the
// case's trajectory (mm → m), its first obstacle and its tissue and controller parameters. The dry run of
// the Plan step and the live session of the Guide step run exactly this.
#include "needlesteer/engine/closed_loop.hpp"
#include "needlesteer/io/files/case_file.hpp"

namespace needlesteer::io {

engine::Scenario caseScenario(const Case& c);

}  // namespace needlesteer::io
