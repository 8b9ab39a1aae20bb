#include "needlesteer/ui/segment_panel.hpp"

#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSlider>
#include <QTreeWidget>
#include <QVBoxLayout>

namespace needlesteer::ui {

SegmentPanel::SegmentPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(new QLabel(tr("<b>Thresholds</b> (HU) — the overlay previews them"), this));
  foam_ = addSlider(tr("Air / foam"), tr("Voxels above this are foam (air −1000, soft foams −950…−800)"), -1000, -500,
                    &foamValue_);
  obstacle_ = addSlider(tr("Obstacle from"), tr("Voxels between this and the bright threshold, inside the foam, are obstacles"),
                        -800, 400, &obstacleValue_);
  bright_ = addSlider(tr("Bright (thread, markers)"), tr("Voxels above this are metal or ceramic: the thread and the markers"),
                      0, 3000, &brightValue_);
  opacity_ = addSlider(tr("Overlay opacity (%)"), tr("How strongly the labels cover the CT in the slice views"), 0, 100,
                       nullptr);
  opacity_->setValue(40);
  connect(opacity_, &QSlider::valueChanged, this, [this](int v) { emit opacityChanged(v / 100.0); });
  setParameters(io::CaseParameters{});
  segment_ = new QPushButton(tr("Segment foam, thread and markers"), this);
  segment_->setToolTip(tr("One click: the foam block, the thread's centerline, the markers and the obstacles (Ctrl+G)"));
  segment_->setShortcut(QKeySequence(tr("Ctrl+G")));
  connect(segment_, &QPushButton::clicked, this, &SegmentPanel::segmentRequested);
  layout->addWidget(segment_);
  results_ = new QTreeWidget(this);
  results_->setColumnCount(2);
  results_->setHeaderLabels({tr("Result"), tr("Value")});
  layout->addWidget(results_, 1);
}

QSlider* SegmentPanel::addSlider(const QString& label, const QString& tip, int min, int max, QLabel** valueLabel) {
  auto* row = new QHBoxLayout;
  auto* name = new QLabel(label, this);
  name->setMinimumWidth(120);
  auto* slider = new QSlider(Qt::Horizontal, this);
  slider->setRange(min, max);
  slider->setToolTip(tip);
  name->setToolTip(tip);
  row->addWidget(name);
  row->addWidget(slider, 1);
  auto* value = new QLabel(this);
  value->setMinimumWidth(48);
  row->addWidget(value);
  connect(slider, &QSlider::valueChanged, value, [value](int v) { value->setNum(v); });
  if (valueLabel != nullptr) {
    *valueLabel = value;
    connect(slider, &QSlider::valueChanged, this, &SegmentPanel::thresholdsChanged);
  }
  static_cast<QVBoxLayout*>(layout())->addLayout(row);
  return slider;
}

io::CaseParameters SegmentPanel::parameters(io::CaseParameters p) const {
  p.foamThresholdHu = foam_->value();
  p.brightThresholdHu = bright_->value();
  p.obstacleMinHu = obstacle_->value();
  return p;
}

void SegmentPanel::setParameters(const io::CaseParameters& p) {
  const QSignalBlocker a(foam_), b(bright_), c(obstacle_);
  foam_->setValue(static_cast<int>(std::lround(p.foamThresholdHu)));
  bright_->setValue(static_cast<int>(std::lround(p.brightThresholdHu)));
  obstacle_->setValue(static_cast<int>(std::lround(p.obstacleMinHu)));
  foamValue_->setNum(foam_->value());
  brightValue_->setNum(bright_->value());
  obstacleValue_->setNum(obstacle_->value());
}

void SegmentPanel::showResults(const io::Segmentation* s, const io::Case& c) {
  results_->clear();
  if (!c.labels) return;
  auto add = [this](QTreeWidgetItem* parent, const QString& name, const QString& value) {
    auto* item = parent != nullptr ? new QTreeWidgetItem(parent) : new QTreeWidgetItem(results_);
    item->setText(0, name);
    item->setText(1, value);
    return item;
  };
  const double mm3 = c.labels->voxelVolume();
  auto* foam = add(nullptr, tr("Foam"), tr("%1 mm³").arg(double(c.labels->count(io::kLabelFoam)) * mm3, 0, 'f', 0));
  if (s != nullptr) {
    const auto& f = s->foam;
    add(foam, tr("Size"), tr("%1 × %2 × %3 mm")
                              .arg(f.boundsMax[0] - f.boundsMin[0], 0, 'f', 1)
                              .arg(f.boundsMax[1] - f.boundsMin[1], 0, 'f', 1)
                              .arg(f.boundsMax[2] - f.boundsMin[2], 0, 'f', 1));
    add(foam, tr("Mean density"), tr("%1 HU").arg(f.meanHu, 0, 'f', 0));
  }
  double thread = 0;
  for (size_t i = 1; i < c.threadCenterline.size(); ++i)
    thread += std::hypot(c.threadCenterline[i][0] - c.threadCenterline[i - 1][0],
                         c.threadCenterline[i][1] - c.threadCenterline[i - 1][1],
                         c.threadCenterline[i][2] - c.threadCenterline[i - 1][2]);
  auto* t = add(nullptr, tr("Thread"), c.threadCenterline.empty() ? tr("not found") : tr("%1 mm").arg(thread, 0, 'f', 1));
  if (!c.threadCenterline.empty()) add(t, tr("Centerline points"), QString::number(c.threadCenterline.size()));
  auto* m = add(nullptr, tr("Markers"), QString::number(c.markers.size()));
  if (s != nullptr && !s->markers.empty()) {
    double v = 0;
    for (const auto& b : s->markers) v += b.volume;
    add(m, tr("Mean volume"), tr("%1 mm³").arg(v / double(s->markers.size()), 0, 'f', 2));
  }
  auto* o = add(nullptr, tr("Obstacles"), QString::number(c.obstacles.size()));
  for (size_t i = 0; i < c.obstacles.size(); ++i) {
    const auto& ob = c.obstacles[i];
    add(o, tr("Obstacle %1").arg(i + 1),
        tr("r %1 mm at (%2, %3) mm").arg(ob.radius, 0, 'f', 1).arg(ob.centre[0], 0, 'f', 1).arg(ob.centre[1], 0, 'f', 1));
  }
  if (s != nullptr)
    for (const auto& w : s->warnings) add(nullptr, tr("Warning"), QString::fromStdString(w));
  results_->expandAll();
  results_->resizeColumnToContents(0);
}

std::shared_ptr<io::LabelImage> thresholdPreview(const io::Volume& v, const io::CaseParameters& p) {
  auto out = std::make_shared<io::LabelImage>();
  out->size = v.size;
  out->spacing = v.spacing;
  out->origin = v.origin;
  out->direction = v.direction;
  out->labels.resize(v.voxels.size());
  for (size_t i = 0; i < v.voxels.size(); ++i) {
    const double hu = v.voxels[i];
    out->labels[i] = hu < p.foamThresholdHu     ? io::kLabelAir
                     : hu < p.obstacleMinHu     ? io::kLabelFoam
                     : hu < p.brightThresholdHu ? io::kLabelObstacle
                                                : io::kLabelThread;
  }
  return out;
}

}  // namespace needlesteer::ui
