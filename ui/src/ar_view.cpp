#include "needlesteer/ui/ar_view.hpp"

#include <QCheckBox>
#include <QHBoxLayout>
#include <QPushButton>
#include <QVBoxLayout>

namespace needlesteer::ui {

ArCameraView::ArCameraView(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* panes = new QHBoxLayout;
  top_ = new ArCameraPane(tr("Top"), this);
  front_ = new ArCameraPane(tr("Front"), this);
  panes->addWidget(top_, 1);
  panes->addWidget(front_, 1);
  layout->addLayout(panes, 1);

  auto* row = new QHBoxLayout;
  trajectory_ = new QCheckBox(tr("Trajectory"), this);
  trajectory_->setToolTip(tr("The planned path from the entry to the target"));
  needle_ = new QCheckBox(tr("Needle"), this);
  needle_->setToolTip(tr("The simulated needle"));
  outline_ = new QCheckBox(tr("Foam outline"), this);
  outline_->setToolTip(tr("The outline of the deformed foam"));
  stress_ = new QCheckBox(tr("Stress"), this);
  stress_->setToolTip(tr("Von Mises stress, blue (low) to red (high)"));
  const std::pair<QCheckBox*, ArLayer> boxes[] = {{trajectory_, ArLayer::Trajectory},
                                                  {needle_, ArLayer::Needle},
                                                  {outline_, ArLayer::Outline},
                                                  {stress_, ArLayer::Stress}};
  for (const auto& [box, layer] : boxes) {
    box->setChecked(true);
    row->addWidget(box);
    connect(box, &QCheckBox::toggled, this, [this, layer = layer](bool on) {
      top_->setLayerVisible(layer, on);
      front_->setLayerVisible(layer, on);
    });
  }
  row->addStretch(1);
  playBoth_ = new QPushButton(tr("Play/Pause both"), this);
  playBoth_->setToolTip(tr("Play or pause both cameras"));
  connect(playBoth_, &QPushButton::clicked, this, [this] {
    if (top_->isPlaying() || front_->isPlaying()) {
      pause();
    } else {
      play();
    }
  });
  row->addWidget(playBoth_);
  layout->addLayout(row);
}

void ArCameraView::setOverlay(const ArOverlayScene& scene) {
  top_->setOverlay(scene);
  front_->setOverlay(scene);
}

QCheckBox* ArCameraView::layerCheckBox(ArLayer layer) const {
  switch (layer) {
    case ArLayer::Trajectory:
      return trajectory_;
    case ArLayer::Needle:
      return needle_;
    case ArLayer::Outline:
      return outline_;
    case ArLayer::Stress:
      return stress_;
  }
  return nullptr;
}

void ArCameraView::setLayerVisible(ArLayer layer, bool visible) { layerCheckBox(layer)->setChecked(visible); }
bool ArCameraView::layerVisible(ArLayer layer) const { return layerCheckBox(layer)->isChecked(); }

void ArCameraView::play() {
  top_->play();
  front_->play();
}

void ArCameraView::pause() {
  top_->pause();
  front_->pause();
}

}  // namespace needlesteer::ui
