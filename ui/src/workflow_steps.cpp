#include "needlesteer/ui/workflow_steps.hpp"

#include <QCoreApplication>

#include "needlesteer/ui/case_document.hpp"

namespace needlesteer::ui {

QString stepTitle(Step step) {
  switch (step) {
    case Step::Import: return QCoreApplication::translate("needlesteer::ui::Workflow", "1  Import");
    case Step::Segment: return QCoreApplication::translate("needlesteer::ui::Workflow", "2  Segment");
    case Step::Mesh: return QCoreApplication::translate("needlesteer::ui::Workflow", "3  Mesh");
    case Step::Plan: return QCoreApplication::translate("needlesteer::ui::Workflow", "4  Plan");
    case Step::Guide: return QCoreApplication::translate("needlesteer::ui::Workflow", "5  Guide");
    case Step::Replay: return QCoreApplication::translate("needlesteer::ui::Workflow", "6  Replay");
  }
  return {};
}

QString stepRequirement(const CaseDocument& d, Step step) {
  switch (step) {
    case Step::Import: return {};
    case Step::Segment:
      if (!d.hasImage() && !d.hasSegmentation())
        return QCoreApplication::translate("needlesteer::ui::Workflow", "Needs an image: import a CT first (step 1).");
      return {};
    case Step::Mesh:
      if (!d.hasSegmentation())
        return QCoreApplication::translate("needlesteer::ui::Workflow", "Needs a segmentation: segment the foam first (step 2).");
      return {};
    case Step::Plan:
      if (!d.hasMesh())
        return QCoreApplication::translate("needlesteer::ui::Workflow", "Needs a tissue mesh: mesh the segmentation first (step 3).");
      return {};
    case Step::Guide:
      if (!d.hasMesh())
        return QCoreApplication::translate("needlesteer::ui::Workflow", "Needs a tissue mesh: mesh the segmentation first (step 3).");
      if (!d.hasTrajectory())
        return QCoreApplication::translate("needlesteer::ui::Workflow", "Needs a planned path: plan the trajectory first (step 4).");
      return {};
    case Step::Replay:
      return {};  // opens a recording: needs no case
  }
  return {};
}

bool stepAvailable(const CaseDocument& d, Step step) { return stepRequirement(d, step).isEmpty(); }

QString nextAction(const CaseDocument& d) {
  if (!d.hasImage() && !d.hasSegmentation())
    return QCoreApplication::translate("needlesteer::ui::Workflow", "Next: import a CT (File → Open image or folder), or File → Open demo case.");
  if (!d.hasSegmentation()) return QCoreApplication::translate("needlesteer::ui::Workflow", "Next: segment the foam, thread and markers (step 2).");
  if (!d.hasMesh()) return QCoreApplication::translate("needlesteer::ui::Workflow", "Next: mesh the tissue (step 3).");
  if (!d.hasTrajectory()) return QCoreApplication::translate("needlesteer::ui::Workflow", "Next: plan the trajectory: from the thread, or place points in the slices (step 4).");
  return QCoreApplication::translate("needlesteer::ui::Workflow", "Plan ready: check its clearance, run a dry run, and save the case.");
}

}  // namespace needlesteer::ui
