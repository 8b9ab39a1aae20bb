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

std::vector<io::PointMm> controlPointsFromCenterline(const std::vector<io::PointMm>& c, double spacingMm) {
  if (c.size() < 2) return c;
  std::vector<double> arc{0.0};
  for (size_t i = 1; i < c.size(); ++i)
    arc.push_back(arc.back() + std::hypot(c[i][0] - c[i - 1][0], c[i][1] - c[i - 1][1], c[i][2] - c[i - 1][2]));
  const double length = arc.back();
  const int segments = std::max(1, static_cast<int>(std::lround(length / std::max(spacingMm, 1e-3))));
  std::vector<io::PointMm> out{c.front()};
  // The centerline point nearest to each equally spaced arc length (not interpolated: they lie on it).
  size_t j = 0;
  for (int s = 1; s < segments; ++s) {
    const double target = length * s / segments;
    while (j + 1 < arc.size() && arc[j + 1] < target) ++j;
    const size_t k = (j + 1 < arc.size() && arc[j + 1] - target < target - arc[j]) ? j + 1 : j;
    if (c[k] != out.back()) out.push_back(c[k]);
  }
  if (c.back() != out.back()) out.push_back(c.back());
  return out;
}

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
