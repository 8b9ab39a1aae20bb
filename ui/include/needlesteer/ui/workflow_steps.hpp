#pragma once
// The planning workflow as steps: Import → Segment → Mesh → Plan → Guide → Replay. A step may be entered
// only when what it needs exists; what is missing is said in words (the step's tooltip), and so is what to
// do next (the status bar).
#include <QString>
#include <array>

namespace needlesteer::ui {

class CaseDocument;

enum class Step { Import = 0, Segment, Mesh, Plan, Guide, Replay };
inline constexpr std::array<Step, 6> kSteps{Step::Import, Step::Segment, Step::Mesh, Step::Plan, Step::Guide, Step::Replay};

QString stepTitle(Step step);
// Empty when the step can be entered; otherwise what is missing.
QString stepRequirement(const CaseDocument& document, Step step);
bool stepAvailable(const CaseDocument& document, Step step);
// What the user should do next, for the status bar.
QString nextAction(const CaseDocument& document);

}  // namespace needlesteer::ui
