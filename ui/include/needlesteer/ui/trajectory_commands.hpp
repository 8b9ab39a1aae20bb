#pragma once
// Undoable edits of the planned trajectory (QUndoStack): each command keeps the control points before and
// after, so undo and redo restore them exactly; consecutive drags of one point merge into one command.
#include <QUndoCommand>
#include <vector>

#include "needlesteer/io/files/case_file.hpp"
#include "needlesteer/io/files/case_planning.hpp"

namespace needlesteer::ui {

class CaseDocument;

class TrajectoryCommand : public QUndoCommand {
 public:
  TrajectoryCommand(CaseDocument* document, std::vector<io::PointMm> after, io::TrajectorySource source,
                    const QString& text);
  void undo() override;
  void redo() override;

 protected:
  CaseDocument* document_;
  std::vector<io::PointMm> before_, after_;
  io::TrajectorySource sourceBefore_, sourceAfter_;
};

// Appends a point: the new target.
class AddControlPointCommand : public TrajectoryCommand {
 public:
  AddControlPointCommand(CaseDocument* document, const io::PointMm& point);
};

// Inserts a point before `index` (0: a new entry; size(): the same as adding).
class InsertControlPointCommand : public TrajectoryCommand {
 public:
  InsertControlPointCommand(CaseDocument* document, int index, const io::PointMm& point);
};

class MoveControlPointCommand : public TrajectoryCommand {
 public:
  MoveControlPointCommand(CaseDocument* document, int index, const io::PointMm& point);
  int id() const override { return 1; }
  // A drag sends many moves of one point: they become one step of the history.
  bool mergeWith(const QUndoCommand* other) override;
  int index() const { return index_; }

 private:
  int index_;
};

class DeleteControlPointCommand : public TrajectoryCommand {
 public:
  DeleteControlPointCommand(CaseDocument* document, int index);
};

// Replaces every control point (the trajectory from the thread's centerline, or clearing it).
class SetTrajectoryCommand : public TrajectoryCommand {
 public:
  SetTrajectoryCommand(CaseDocument* document, std::vector<io::PointMm> points, io::TrajectorySource source,
                       const QString& text);
};

// Control points along a centerline: both ends and about one every `spacingMm` of arc length in between
// (io/files/case_planning.hpp, which the CLI's `plan` uses too).
using io::controlPointsFromCenterline;

// Where a point clicked in a view goes: the index to insert it at when it lies within `toleranceMm` of the
// curve between two control points, or the end (append) otherwise.
int insertionIndex(const std::vector<io::PointMm>& controlPoints, const io::PointMm& point, double toleranceMm);

}  // namespace needlesteer::ui
