#include "needlesteer/ui/trajectory_commands.hpp"

#include <QCoreApplication>
#include <algorithm>
#include <cmath>

#include "needlesteer/ui/case_document.hpp"

namespace needlesteer::ui {

namespace {

std::vector<io::PointMm> inserted(std::vector<io::PointMm> points, int index, const io::PointMm& p) {
  index = std::clamp(index, 0, static_cast<int>(points.size()));
  points.insert(points.begin() + index, p);
  return points;
}

std::vector<io::PointMm> moved(std::vector<io::PointMm> points, int index, const io::PointMm& p) {
  if (index >= 0 && index < static_cast<int>(points.size())) points[static_cast<size_t>(index)] = p;
  return points;
}

std::vector<io::PointMm> erased(std::vector<io::PointMm> points, int index) {
  if (index >= 0 && index < static_cast<int>(points.size())) points.erase(points.begin() + index);
  return points;
}

double distanceToSegment(const io::PointMm& p, const io::PointMm& a, const io::PointMm& b) {
  double ab2 = 0, t = 0;
  for (int i = 0; i < 3; ++i) {
    ab2 += (b[i] - a[i]) * (b[i] - a[i]);
    t += (p[i] - a[i]) * (b[i] - a[i]);
  }
  t = ab2 > 0 ? std::clamp(t / ab2, 0.0, 1.0) : 0.0;
  double d2 = 0;
  for (int i = 0; i < 3; ++i) {
    const double q = a[i] + t * (b[i] - a[i]) - p[i];
    d2 += q * q;
  }
  return std::sqrt(d2);
}

}  // namespace

TrajectoryCommand::TrajectoryCommand(CaseDocument* document, std::vector<io::PointMm> after,
                                     io::TrajectorySource source, const QString& text)
    : QUndoCommand(text),
      document_(document),
      before_(document->data().trajectory.controlPoints),
      after_(std::move(after)),
      sourceBefore_(document->data().trajectory.source),
      sourceAfter_(source) {}

void TrajectoryCommand::undo() { document_->applyControlPoints(before_, sourceBefore_); }
void TrajectoryCommand::redo() { document_->applyControlPoints(after_, sourceAfter_); }

AddControlPointCommand::AddControlPointCommand(CaseDocument* document, const io::PointMm& point)
    : TrajectoryCommand(document, inserted(document->data().trajectory.controlPoints,
                                           static_cast<int>(document->data().trajectory.controlPoints.size()), point),
                        io::TrajectorySource::Manual, QCoreApplication::translate("needlesteer::ui::TrajectoryCommand", "Add point")) {}

InsertControlPointCommand::InsertControlPointCommand(CaseDocument* document, int index, const io::PointMm& point)
    : TrajectoryCommand(document, inserted(document->data().trajectory.controlPoints, index, point),
                        io::TrajectorySource::Manual, QCoreApplication::translate("needlesteer::ui::TrajectoryCommand", "Insert point")) {}

MoveControlPointCommand::MoveControlPointCommand(CaseDocument* document, int index, const io::PointMm& point)
    : TrajectoryCommand(document, moved(document->data().trajectory.controlPoints, index, point),
                        io::TrajectorySource::Manual, QCoreApplication::translate("needlesteer::ui::TrajectoryCommand", "Move point")),
      index_(index) {}

bool MoveControlPointCommand::mergeWith(const QUndoCommand* other) {
  const auto* move = dynamic_cast<const MoveControlPointCommand*>(other);
  if (move == nullptr || move->index_ != index_) return false;
  after_ = move->after_;
  return true;
}

DeleteControlPointCommand::DeleteControlPointCommand(CaseDocument* document, int index)
    : TrajectoryCommand(document, erased(document->data().trajectory.controlPoints, index),
                        io::TrajectorySource::Manual, QCoreApplication::translate("needlesteer::ui::TrajectoryCommand", "Delete point")) {}

SetTrajectoryCommand::SetTrajectoryCommand(CaseDocument* document, std::vector<io::PointMm> points,
                                           io::TrajectorySource source, const QString& text)
    : TrajectoryCommand(document, std::move(points), source, text) {}

int insertionIndex(const std::vector<io::PointMm>& cps, const io::PointMm& p, double toleranceMm) {
  int best = static_cast<int>(cps.size());
  double bestDistance = toleranceMm;
  for (size_t i = 0; i + 1 < cps.size(); ++i) {
    const double d = distanceToSegment(p, cps[i], cps[i + 1]);
    if (d <= bestDistance) {
      bestDistance = d;
      best = static_cast<int>(i) + 1;
    }
  }
  return best;
}

}  // namespace needlesteer::ui
