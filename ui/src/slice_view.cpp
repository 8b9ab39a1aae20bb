#include "needlesteer/ui/slice_view.hpp"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <iterator>

namespace needlesteer::ui {

namespace {

constexpr int kInfoHeight = 18;          // px above the slice for its name and position
constexpr double kPickRadiusPx = 8.0;    // a press this close to a control point drags it
constexpr double kWindowPerPixel = 1.0 / 250.0;  // right-drag: fraction of the window per pixel

struct Axes {
  Eigen::Vector3d u, v, w;
};

// Radiological display (3D Slicer's): axial L right, P down; coronal L right, S up; sagittal P right, S up.
Axes axesOf(SliceOrientation orientation) {
  switch (orientation) {
    case SliceOrientation::Axial: return {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()};
    case SliceOrientation::Coronal: return {Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY()};
    case SliceOrientation::Sagittal: return {Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX()};
  }
  return {};
}

QString orientationName(SliceOrientation orientation) {
  switch (orientation) {
    case SliceOrientation::Axial: return SliceView::tr("Axial");
    case SliceOrientation::Coronal: return SliceView::tr("Coronal");
    case SliceOrientation::Sagittal: return SliceView::tr("Sagittal");
  }
  return {};
}

char axisLetter(SliceOrientation orientation) {
  switch (orientation) {
    case SliceOrientation::Axial: return 'z';
    case SliceOrientation::Coronal: return 'y';
    case SliceOrientation::Sagittal: return 'x';
  }
  return '?';
}

}  // namespace

SliceView::SliceView(SliceOrientation orientation, QWidget* parent) : QWidget(parent), orientation_(orientation) {
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(160, 160);
  setAttribute(Qt::WA_OpaquePaintEvent);
  const Axes axes = axesOf(orientation_);
  plane_.u = axes.u;
  plane_.v = axes.v;
  plane_.w = axes.w;
}

SliceView::~SliceView() = default;

void SliceView::setVolume(std::shared_ptr<const io::Volume> volume) {
  volume_ = std::move(volume);
  window_ = kDefaultWindow;
  level_ = kDefaultLevel;
  zoom_ = 1.0;
  pan_ = QPointF();
  rebuildGeometry();
  if (volume_ && !volume_->empty()) {
    const auto centre = volume_->indexToPhysical(
        {(volume_->size[0] - 1) / 2.0, (volume_->size[1] - 1) / 2.0, (volume_->size[2] - 1) / 2.0});
    cursor_ = Eigen::Vector3d(centre[0], centre[1], centre[2]);
  } else {
    cursor_.setZero();
  }
  sliceIndex_ = stack_.nearestIndex(cursor_);
  plane_ = stack_.count > 0 ? stack_.plane(sliceIndex_) : plane_;
  updateSliceImage();
}

void SliceView::setLabels(std::shared_ptr<const io::LabelImage> labels) {
  labels_ = std::move(labels);
  updateSliceImage();
}

void SliceView::setLabelOpacity(double opacity) {
  labelOpacity_ = std::clamp(opacity, 0.0, 1.0);
  updateSliceImage();
}

void SliceView::setWindowLevel(double window, double level) {
  if (!std::isfinite(window) || !std::isfinite(level)) return;
  window_ = std::max(window, 1.0);
  level_ = level;
  updateSliceImage();
}

void SliceView::setCursor(const Eigen::Vector3d& lpsMm) {
  if (!lpsMm.allFinite()) return;
  cursor_ = lpsMm;
  if (stack_.count > 0) {
    const int index = stack_.nearestIndex(cursor_);
    if (index != sliceIndex_) {
      sliceIndex_ = index;
      plane_ = stack_.plane(sliceIndex_);
      updateSliceImage();
      emit sliceChanged(sliceIndex_);
      return;
    }
  }
  update();
}

void SliceView::setCrosshairVisible(bool visible) {
  crosshairVisible_ = visible;
  update();
}

int SliceView::sliceCount() const { return stack_.count; }

void SliceView::setSliceIndex(int index) {
  if (stack_.count <= 0) return;
  index = std::clamp(index, 0, stack_.count - 1);
  if (index == sliceIndex_) return;
  sliceIndex_ = index;
  plane_ = stack_.plane(sliceIndex_);
  // The cursor follows onto the new slice (only its normal component changes).
  cursor_ -= plane_.distance(cursor_) * plane_.normal();
  updateSliceImage();
  emit sliceChanged(sliceIndex_);
}

void SliceView::setTrajectory(const std::vector<Eigen::Vector3d>& pointsMm) {
  trajectory_.clear();
  std::copy_if(pointsMm.begin(), pointsMm.end(), std::back_inserter(trajectory_), [](const Eigen::Vector3d& p) { return p.allFinite(); });
  update();
}

void SliceView::setControlPoints(const std::vector<Eigen::Vector3d>& pointsMm, int selectedIndex) {
  controlPoints_ = pointsMm;
  selectedControlPoint_ = selectedIndex;
  update();
}

void SliceView::setPlacementEnabled(bool enabled) {
  placementEnabled_ = enabled;
  QWidget::setCursor(enabled ? Qt::CrossCursor : Qt::ArrowCursor);
}

QImage SliceView::grabFrame() {
  QImage frame(std::max(width(), 1), std::max(height(), 1), QImage::Format_RGB32);
  QPainter painter(&frame);
  paintInto(painter);
  return frame;
}

QRectF SliceView::sliceRect() const {
  if (!volume_ || volume_->empty() || plane_.width <= 0) return {};
  const QRectF area(2, kInfoHeight, std::max(width() - 4, 1), std::max(height() - kInfoHeight - 2, 1));
  const double scale = zoom_ * std::min(area.width() / plane_.widthMm(), area.height() / plane_.heightMm());  // px/mm
  const QSizeF size(plane_.widthMm() * scale, plane_.heightMm() * scale);
  return QRectF(area.center() + pan_ - QPointF(size.width() / 2, size.height() / 2), size);
}

void SliceView::setZoom(double zoom, const QPointF& about) {
  if (!std::isfinite(zoom)) return;
  const QRectF before = sliceRect();
  zoom_ = std::clamp(zoom, kMinZoom, kMaxZoom);
  const QRectF after = sliceRect();
  if (!before.isEmpty()) {
    // Keep the point under `about` where it is: same fraction of the rectangle before and after.
    const QPointF fraction((about.x() - before.left()) / before.width(), (about.y() - before.top()) / before.height());
    const QPointF wanted(about.x() - fraction.x() * after.width(), about.y() - fraction.y() * after.height());
    pan_ += wanted - after.topLeft();
  }
  update();
}

void SliceView::panBy(const QPointF& pixels) {
  pan_ += pixels;
  update();
}

void SliceView::resetView() {
  zoom_ = 1.0;
  pan_ = QPointF();
  update();
}

std::optional<Eigen::Vector3d> SliceView::widgetToLps(const QPointF& position) const {
  const QRectF rect = sliceRect();
  if (rect.isEmpty() || !rect.contains(position)) return std::nullopt;
  // Sample c's cell spans [c − ½, c + ½]: the rectangle's left edge is c = −½.
  const double c = (position.x() - rect.left()) / rect.width() * plane_.width - 0.5;
  const double r = (position.y() - rect.top()) / rect.height() * plane_.height - 0.5;
  return plane_.samplePoint(c, r);
}

std::optional<QPointF> SliceView::lpsToWidget(const Eigen::Vector3d& lpsMm) const {
  const QRectF rect = sliceRect();
  if (rect.isEmpty()) return std::nullopt;
  const Eigen::Vector2d cr = plane_.sampleCoordinates(lpsMm);
  return QPointF(rect.left() + (cr.x() + 0.5) / plane_.width * rect.width(),
                 rect.top() + (cr.y() + 0.5) / plane_.height * rect.height());
}

void SliceView::rebuildGeometry() {
  const Axes axes = axesOf(orientation_);
  if (volume_ && !volume_->empty()) {
    stack_ = makeSliceStack(*volume_, axes.u, axes.v, axes.w);
  } else {
    stack_ = SliceStack{};
    stack_.first.u = axes.u;
    stack_.first.v = axes.v;
    stack_.first.w = axes.w;
  }
}

void SliceView::updateSliceImage() {
  if (volume_ && !volume_->empty() && stack_.count > 0) {
    image_ = reslice(*volume_, labels_.get(), plane_, {window_, level_, labelOpacity_, Interpolation::Nearest});
  } else {
    image_ = QImage();
  }
  update();
}

void SliceView::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  paintInto(painter);
}

void SliceView::paintInto(QPainter& painter) const {
  painter.fillRect(QRect(0, 0, width(), height()), QColor(24, 24, 28));
  painter.setPen(QColor(220, 220, 220));
  const QRectF rect = sliceRect();
  if (image_.isNull() || rect.isEmpty()) {
    painter.drawText(QRect(0, 0, width(), height()), Qt::AlignCenter, tr("%1: no image").arg(orientationName(orientation_)));
    return;
  }
  // Nearest-neighbour scaling: one voxel is one flat cell, as radiologists expect when zoomed in.
  painter.setRenderHint(QPainter::SmoothPixmapTransform, false);
  painter.drawImage(rect, image_);

  painter.save();
  painter.setClipRect(rect);
  painter.setRenderHint(QPainter::Antialiasing, true);
  const double halfSlab = stack_.step / 2;
  const auto toWidget = [&](const Eigen::Vector3d& p) { return *lpsToWidget(p); };

  // Trajectory: its projection thin and dashed, the part within the slice's slab thick and solid.
  if (trajectory_.size() >= 2) {
    QPen dashed(kTrajectoryColour, 1.0, Qt::DashLine);
    painter.setPen(dashed);
    QPainterPath path;
    path.moveTo(toWidget(trajectory_.front()));
    for (size_t i = 1; i < trajectory_.size(); ++i) path.lineTo(toWidget(trajectory_[i]));
    painter.drawPath(path);
    painter.setPen(QPen(kTrajectoryColour, 3.0, Qt::SolidLine, Qt::RoundCap));
    for (size_t i = 1; i < trajectory_.size(); ++i) {
      const Eigen::Vector3d& a = trajectory_[i - 1];
      const Eigen::Vector3d& b = trajectory_[i];
      const double da = plane_.distance(a), db = plane_.distance(b);
      // The segment's parameters t ∈ [0, 1] with |d(t)| ≤ halfSlab.
      double t0 = 0.0, t1 = 1.0;
      if (std::abs(db - da) < 1e-12) {
        if (std::abs(da) > halfSlab) continue;
      } else {
        double ta = (-halfSlab - da) / (db - da), tb = (halfSlab - da) / (db - da);
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(0.0, ta);
        t1 = std::min(1.0, tb);
        if (t0 > t1) continue;
      }
      painter.drawLine(toWidget(a + t0 * (b - a)), toWidget(a + t1 * (b - a)));
    }
  }

  // Control points: full size on this slice, small and hollow off it; the selected one filled.
  for (size_t i = 0; i < controlPoints_.size(); ++i) {
    if (!controlPoints_[i].allFinite()) continue;
    const bool onSlice = std::abs(plane_.distance(controlPoints_[i])) <= halfSlab;
    const bool selected = static_cast<int>(i) == selectedControlPoint_;
    painter.setPen(QPen(kControlPointColour, onSlice ? 2.0 : 1.0));
    painter.setBrush(selected ? QBrush(kControlPointColour) : Qt::NoBrush);
    const double radius = onSlice ? 5.0 : 3.0;
    painter.drawEllipse(toWidget(controlPoints_[i]), radius, radius);
  }
  painter.setBrush(Qt::NoBrush);

  if (crosshairVisible_) {
    const QPointF c = toWidget(cursor_);
    painter.setRenderHint(QPainter::Antialiasing, false);
    painter.setPen(QPen(kCrosshairColour, 1.0));
    painter.drawLine(QPointF(rect.left(), c.y()), QPointF(rect.right(), c.y()));
    painter.drawLine(QPointF(c.x(), rect.top()), QPointF(c.x(), rect.bottom()));
  }
  painter.restore();

  // The strip on top, over a zoomed image: slice name, position, window and level.
  painter.fillRect(QRectF(0, 0, width(), kInfoHeight), QColor(24, 24, 28));
  painter.setPen(QColor(220, 220, 220));
  const double along = plane_.origin.dot(plane_.normal());
  painter.drawText(QRectF(4, 0, width() - 8, kInfoHeight), Qt::AlignLeft | Qt::AlignVCenter,
                   tr("%1  %2/%3  %4 = %5 mm  W %6 L %7")
                       .arg(orientationName(orientation_))
                       .arg(sliceIndex_ + 1)
                       .arg(stack_.count)
                       .arg(QLatin1Char(axisLetter(orientation_)))
                       .arg(along, 0, 'f', 2)
                       .arg(window_, 0, 'f', 0)
                       .arg(level_, 0, 'f', 0));
}

int SliceView::nearestControlPoint(const QPointF& position) const {
  int best = -1;
  double bestDistance = kPickRadiusPx;
  for (size_t i = 0; i < controlPoints_.size(); ++i) {
    const auto p = lpsToWidget(controlPoints_[i]);
    if (!p || !controlPoints_[i].allFinite()) continue;
    const double d = std::hypot(p->x() - position.x(), p->y() - position.y());
    if (d <= bestDistance) bestDistance = d, best = static_cast<int>(i);
  }
  return best;
}

void SliceView::moveCursorTo(const QPointF& position) {
  const auto p = widgetToLps(position);
  if (!p) return;
  cursor_ = *p;
  update();
  emit cursorMoved(cursor_);
}

void SliceView::mousePressEvent(QMouseEvent* event) {
  if (!volume_) return;
  dragStart_ = event->pos();
  if (event->button() == Qt::LeftButton) {
    const int picked = nearestControlPoint(event->pos());
    if (picked >= 0) {
      drag_ = Drag::ControlPoint;
      draggedPoint_ = picked;
    } else if (placementEnabled_) {
      drag_ = Drag::None;
      if (const auto p = widgetToLps(event->pos())) emit pointClicked(*p);
    } else {
      drag_ = Drag::Cursor;
      moveCursorTo(event->pos());
    }
  } else if (event->button() == Qt::RightButton) {
    drag_ = Drag::WindowLevel;
    dragStartWindow_ = window_;
    dragStartLevel_ = level_;
  } else if (event->button() == Qt::MiddleButton) {
    drag_ = Drag::Pan;
  }
  event->accept();
}

void SliceView::mouseMoveEvent(QMouseEvent* event) {
  switch (drag_) {
    case Drag::Cursor: moveCursorTo(event->pos()); break;
    case Drag::ControlPoint: {
      const auto p = widgetToLps(event->pos());
      if (!p || draggedPoint_ < 0 || draggedPoint_ >= static_cast<int>(controlPoints_.size())) break;
      // Moved in the slice's plane only: the point keeps its distance to the slice.
      const Eigen::Vector3d moved = *p + plane_.distance(controlPoints_[static_cast<size_t>(draggedPoint_)]) * plane_.normal();
      controlPoints_[static_cast<size_t>(draggedPoint_)] = moved;
      update();
      emit controlPointDragged(draggedPoint_, moved);
      break;
    }
    case Drag::WindowLevel: {
      // Slicer's gesture: right = wider window, up = brighter (lower level).
      const QPointF d = event->pos() - dragStart_;
      const double scale = std::max(dragStartWindow_, 1.0) * kWindowPerPixel;
      setWindowLevel(std::max(1.0, dragStartWindow_ + d.x() * scale), dragStartLevel_ + d.y() * scale);
      emit windowLevelChanged(window_, level_);
      break;
    }
    case Drag::Pan: {
      panBy(event->pos() - dragStart_);
      dragStart_ = event->pos();
      break;
    }
    case Drag::None: break;
  }
  event->accept();
}

void SliceView::mouseReleaseEvent(QMouseEvent* event) {
  drag_ = Drag::None;
  draggedPoint_ = -1;
  event->accept();
}

void SliceView::wheelEvent(QWheelEvent* event) {
  if (event->modifiers() & Qt::ControlModifier) {
    // Ctrl + wheel zooms about the mouse, 1.25× per notch.
    setZoom(zoom_ * std::pow(1.25, event->angleDelta().y() / 120.0), event->position());
    event->accept();
    return;
  }
  // One notch (120 eighths of a degree) is one slice; touchpads send fractions, accumulated.
  wheelAccumulated_ += event->angleDelta().y();
  const int steps = wheelAccumulated_ / 120;
  wheelAccumulated_ -= steps * 120;
  if (steps != 0 && stack_.count > 0) {
    const int before = sliceIndex_;
    setSliceIndex(sliceIndex_ + steps);
    if (sliceIndex_ != before) emit cursorMoved(cursor_);
  }
  event->accept();
}

void SliceView::keyPressEvent(QKeyEvent* event) {
  int step = 0;
  switch (event->key()) {
    case Qt::Key_PageUp:
    case Qt::Key_Up: step = 1; break;
    case Qt::Key_PageDown:
    case Qt::Key_Down: step = -1; break;
    case Qt::Key_Home:  // back to the whole field of view
      resetView();
      event->accept();
      return;
    default: QWidget::keyPressEvent(event); return;
  }
  const int before = sliceIndex_;
  setSliceIndex(sliceIndex_ + step);
  if (sliceIndex_ != before) emit cursorMoved(cursor_);
  event->accept();
}

void SliceView::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  update();
}

}  // namespace needlesteer::ui
