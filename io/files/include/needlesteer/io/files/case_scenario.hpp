#pragma once
// A planned case as the engine's closed-loop scenario, built from the case itself: its tetrahedral mesh,
// the supports it names (CaseModel::supports, by default the corner edges of the foam's oriented box), its
// segmented markers M0, M1, … (in the case's order), the needle of the case with its tip before the
// trajectory's entry point, pointing along the trajectory's first segment, and the case's trajectory
// (mm → m), first obstacle and tissue and controller parameters. The plant and the controller share this
// model. The dry run of the Plan step, the live session of the Guide step and `needlesteer-cli insert
// --case` run exactly this.
#include <memory>

#include "needlesteer/engine/closed_loop.hpp"
#include "needlesteer/io/files/case_file.hpp"

namespace needlesteer::io {

// The case's model; an error saying what is missing or wrong (no mesh, no trajectory, fewer than 3
// markers, a marker away from the mesh, supports that select nothing, a path that does not start in the
// foam, a needle that would start inside it).
engine::Result<std::shared_ptr<const engine::ModelGeometry>> caseModelGeometry(const Case& c);

engine::Result<engine::Scenario> caseScenario(const Case& c);

// A plant that is not the controller's twin: the plant of `scenario` (made by caseScenario) on the model
// of `plantCase`, a case planned on the same scan with another mesh (another mesher or size), its own
// supports and markers; the controller keeps its model. The robot is one: both needles start at the same
// pose, the one of the two cases' starts that lies farther back along the insertion, so that neither tip
// starts inside its mesh. An error when the plant case has no model, when its markers are not as many as
// the controller's (they are paired by name), or when a start is refused.
engine::Status setPlantCase(engine::Scenario& scenario, const Case& plantCase);

}  // namespace needlesteer::io
