#include "needlesteer/ui/reslice_view.hpp"

#include <Eigen/Eigenvalues>
#include <QPainter>
#include <QPainterPath>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

namespace needlesteer::ui {

namespace {

constexpr int kInfoHeight = 18;
constexpr double kInPlaneMarginMm = 10.0;  // air around the trajectory in the in-plane view
// Relative spread across the chord under which a trajectory counts as straight (its plane is undefined).
constexpr double kStraightTolerance = 1e-3;

// A unit vector perpendicular to t, as close to `preferred` as possible (or to `fallback` when preferred ∥ t).
Eigen::Vector3d perpendicularTowards(const Eigen::Vector3d& t, const Eigen::Vector3d& preferred,
                                     const Eigen::Vector3d& fallback) {
  Eigen::Vector3d p = preferred - preferred.dot(t) * t;
  if (p.norm() < 1e-3) p = fallback - fallback.dot(t) * t;
  return p.normalized();
}

}  // namespace

ResliceView::ResliceView(ResliceMode mode, QWidget* parent) : QWidget(parent), mode_(mode) {
  setMinimumSize(160, 160);
  setAttribute(Qt::WA_OpaquePaintEvent);
  options_.interpolation = Interpolation::Linear;  // oblique planes: trilinear, not blocky
}

ResliceView::~ResliceView() = default;

void ResliceView::setVolume(std::shared_ptr<const io::Volume> volume) {
  volume_ = std::move(volume);
  rebuild();
}

void ResliceView::setLabels(std::shared_ptr<const io::LabelImage> labels) {
  labels_ = std::move(labels);
  rebuild();
}

void ResliceView::setLabelOpacity(double opacity) {
  options_.labelOpacity = std::clamp(opacity, 0.0, 1.0);
  rebuild();
}

void ResliceView::setWindowLevel(double window, double level) {
  if (!std::isfinite(window) || !std::isfinite(level)) return;
  options_.window = std::max(window, 1.0);
  options_.level = level;
  rebuild();
}

void ResliceView::setTrajectory(const std::vector<Eigen::Vector3d>& pointsMm) {
  trajectory_.clear();
  arc_.clear();
  // Repeated points carry no direction: dropped so every segment has a tangent.
  for (const auto& p : pointsMm) {
    if (!p.allFinite()) continue;
    if (!trajectory_.empty() && (p - trajectory_.back()).norm() < 1e-9) continue;
    arc_.push_back(trajectory_.empty() ? 0.0 : arc_.back() + (p - trajectory_.back()).norm());
    trajectory_.push_back(p);
  }
  arcPosition_ = std::clamp(arcPosition_, 0.0, trajectoryLength());
  rebuild();
}

double ResliceView::trajectoryLength() const { return arc_.empty() ? 0.0 : arc_.back(); }

void ResliceView::setArcPosition(double mm) {
  if (!std::isfinite(mm)) return;
  arcPosition_ = std::clamp(mm, 0.0, trajectoryLength());
  rebuild();
}

void ResliceView::setFieldOfView(double mm) {
  if (!std::isfinite(mm) || mm <= 0) return;
  fieldOfView_ = mm;
  rebuild();
}

Eigen::Vector3d ResliceView::pointAt(double arcMm) const {
  if (trajectory_.empty()) return Eigen::Vector3d::Zero();
  if (trajectory_.size() == 1) return trajectory_.front();
  const double s = std::clamp(arcMm, 0.0, trajectoryLength());
  const size_t i = std::min<size_t>(
      static_cast<size_t>(std::upper_bound(arc_.begin(), arc_.end(), s) - arc_.begin()), trajectory_.size() - 1);
  const size_t a = i - 1;
  const double t = (s - arc_[a]) / (arc_[i] - arc_[a]);
  return trajectory_[a] + t * (trajectory_[i] - trajectory_[a]);
}

Eigen::Vector3d ResliceView::tangentAt(double arcMm) const {
  if (trajectory_.size() < 2) return Eigen::Vector3d::UnitX();
  const double s = std::clamp(arcMm, 0.0, trajectoryLength());
  const size_t i = std::min<size_t>(
      static_cast<size_t>(std::upper_bound(arc_.begin(), arc_.end(), s) - arc_.begin()), trajectory_.size() - 1);
  return (trajectory_[i] - trajectory_[i - 1]).normalized();
}

QRectF ResliceView::sliceRect() const {
  if (!plane_) return {};
  const QRectF area(2, kInfoHeight, std::max(width() - 4, 1), std::max(height() - kInfoHeight - 2, 1));
  const double scale = std::min(area.width() / plane_->widthMm(), area.height() / plane_->heightMm());
  const QSizeF size(plane_->widthMm() * scale, plane_->heightMm() * scale);
  return QRectF(area.center() - QPointF(size.width() / 2, size.height() / 2), size);
}

void ResliceView::rebuild() {
  plane_.reset();
  image_ = QImage();
  if (volume_ && !volume_->empty() && trajectory_.size() >= 2) {
    const double spacing = std::max(*std::min_element(volume_->spacing.begin(), volume_->spacing.end()), 1e-3);
    SlicePlane p;
    p.spacingU = p.spacingV = spacing;
    if (mode_ == ResliceMode::NeedlesEye) {
      // Looking down the needle: the normal is the tangent, superior (+z) up where it can be.
      const Eigen::Vector3d t = tangentAt(arcPosition_);
      p.w = t;
      p.v = perpendicularTowards(t, -Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY());
      p.u = p.v.cross(p.w);
      p.width = p.height = std::max(2, static_cast<int>(std::ceil(fieldOfView_ / spacing)));
      p.origin = pointAt(arcPosition_) - (p.width - 1) / 2.0 * spacing * (p.u + p.v);
    } else {
      // The trajectory's best-fit plane (normal: least principal axis), oriented towards +z as an axial view.
      Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
      for (const auto& q : trajectory_) centroid += q;
      centroid /= static_cast<double>(trajectory_.size());
      Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
      for (const auto& q : trajectory_) covariance += (q - centroid) * (q - centroid).transpose();
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
      const Eigen::Vector3d chord = (trajectory_.back() - trajectory_.front()).normalized();
      Eigen::Vector3d w;
      if (eigen.eigenvalues()[1] <= kStraightTolerance * kStraightTolerance * eigen.eigenvalues()[2]) {
        w = perpendicularTowards(chord, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY());
      } else {
        w = eigen.eigenvectors().col(0).normalized();
      }
      if (w.z() < 0 || (std::abs(w.z()) < 1e-9 && w.y() < 0)) w = -w;
      p.w = w;
      p.u = perpendicularTowards(w, chord, Eigen::Vector3d::UnitX());
      p.v = p.w.cross(p.u);
      // The trajectory's extent in the plane, with a margin, at least the field of view.
      double loU = 1e300, hiU = -1e300, loV = 1e300, hiV = -1e300;
      for (const auto& q : trajectory_) {
        loU = std::min(loU, (q - centroid).dot(p.u)), hiU = std::max(hiU, (q - centroid).dot(p.u));
        loV = std::min(loV, (q - centroid).dot(p.v)), hiV = std::max(hiV, (q - centroid).dot(p.v));
      }
      const double widthMm = std::max(hiU - loU + 2 * kInPlaneMarginMm, fieldOfView_);
      const double heightMm = std::max(hiV - loV + 2 * kInPlaneMarginMm, fieldOfView_);
      p.width = std::max(2, static_cast<int>(std::ceil(widthMm / spacing)));
      p.height = std::max(2, static_cast<int>(std::ceil(heightMm / spacing)));
      const Eigen::Vector3d centre = centroid + (loU + hiU) / 2 * p.u + (loV + hiV) / 2 * p.v;
      p.origin = centre - (p.width - 1) / 2.0 * spacing * p.u - (p.height - 1) / 2.0 * spacing * p.v;
    }
    plane_ = p;
    image_ = reslice(*volume_, labels_.get(), p, options_);
  }
  update();
}

QImage ResliceView::grabFrame() {
  QImage frame(std::max(width(), 1), std::max(height(), 1), QImage::Format_RGB32);
  QPainter painter(&frame);
  paintInto(painter);
  return frame;
}

void ResliceView::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  paintInto(painter);
}

void ResliceView::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  update();
}

void ResliceView::wheelEvent(QWheelEvent* event) {
  wheelAccumulated_ += event->angleDelta().y();
  const int steps = wheelAccumulated_ / 120;
  wheelAccumulated_ -= steps * 120;
  if (steps != 0 && trajectory_.size() >= 2) {
    const double before = arcPosition_;
    setArcPosition(arcPosition_ + steps * kWheelStepMm);
    if (arcPosition_ != before) emit arcPositionChanged(arcPosition_);
  }
  event->accept();
}

void ResliceView::paintInto(QPainter& painter) const {
  painter.fillRect(QRect(0, 0, width(), height()), QColor(24, 24, 28));
  painter.setPen(QColor(220, 220, 220));
  const QString name = mode_ == ResliceMode::InPlane ? tr("In-plane") : tr("Needle's eye");
  const QRectF rect = sliceRect();
  if (!plane_ || image_.isNull() || rect.isEmpty()) {
    painter.drawText(QRect(0, 0, width(), height()), Qt::AlignCenter, tr("%1: no trajectory").arg(name));
    return;
  }
  painter.drawText(QRectF(4, 0, width() - 8, kInfoHeight), Qt::AlignLeft | Qt::AlignVCenter,
                   tr("%1  %2 / %3 mm").arg(name).arg(arcPosition_, 0, 'f', 1).arg(trajectoryLength(), 0, 'f', 1));
  painter.setRenderHint(QPainter::SmoothPixmapTransform, true);
  painter.drawImage(rect, image_);

  const SlicePlane& p = *plane_;
  const auto toWidget = [&](const Eigen::Vector3d& q) {
    const Eigen::Vector2d cr = p.sampleCoordinates(q);
    return QPointF(rect.left() + (cr.x() + 0.5) / p.width * rect.width(), rect.top() + (cr.y() + 0.5) / p.height * rect.height());
  };
  painter.save();
  painter.setClipRect(rect);
  painter.setRenderHint(QPainter::Antialiasing, true);
  const QPointF at = toWidget(pointAt(arcPosition_));
  if (mode_ == ResliceMode::InPlane) {
    QPainterPath path;
    path.moveTo(toWidget(trajectory_.front()));
    for (size_t i = 1; i < trajectory_.size(); ++i) path.lineTo(toWidget(trajectory_[i]));
    painter.setPen(QPen(kTrajectoryColour, 2.0));
    painter.drawPath(path);
    painter.setPen(QPen(kControlPointColour, 2.0));
    painter.drawEllipse(at, 5.0, 5.0);
  } else {
    // Where the path pierces the plane, with a small cross (not over it, so the tissue there stays visible).
    painter.setPen(QPen(kCrosshairColour, 1.0));
    for (const QPointF d : {QPointF(1, 0), QPointF(0, 1)}) {
      painter.drawLine(at + 8 * d, at + 20 * d);
      painter.drawLine(at - 8 * d, at - 20 * d);
    }
    painter.setPen(QPen(kTrajectoryColour, 2.0));
    painter.drawEllipse(at, 4.0, 4.0);
  }
  painter.restore();
}

}  // namespace needlesteer::ui
