#include "needlesteer/ui/plan_panel.hpp"

#include <QComboBox>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSlider>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>

namespace needlesteer::ui {

PlanPanel::PlanPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* buttons = new QGridLayout;
  fromThread_ = new QPushButton(tr("Trajectory from the thread"), this);
  fromThread_->setToolTip(tr("Control points along the segmented thread's centerline, one every 10 mm (Ctrl+T)"));
  fromThread_->setShortcut(QKeySequence(tr("Ctrl+T")));
  place_ = new QPushButton(tr("Place points"), this);
  place_->setCheckable(true);
  place_->setToolTip(tr("Click in a slice view to add a point (near the path: inserted); drag points to move them (P)"));
  place_->setShortcut(QKeySequence(tr("P")));
  delete_ = new QPushButton(tr("Delete point"), this);
  delete_->setToolTip(tr("Delete the selected control point (Del)"));
  delete_->setShortcut(QKeySequence::Delete);
  clear_ = new QPushButton(tr("Clear"), this);
  clear_->setToolTip(tr("Remove every control point (undoable)"));
  buttons->addWidget(fromThread_, 0, 0, 1, 2);
  buttons->addWidget(place_, 1, 0);
  buttons->addWidget(delete_, 1, 1);
  buttons->addWidget(clear_, 2, 1);
  layout->addLayout(buttons);
  connect(fromThread_, &QPushButton::clicked, this, &PlanPanel::fromThreadRequested);
  connect(place_, &QPushButton::toggled, this, &PlanPanel::placementToggled);
  connect(delete_, &QPushButton::clicked, this, [this] {
    if (selectedPoint() >= 0) emit deleteRequested(selectedPoint());
  });
  connect(clear_, &QPushButton::clicked, this, &PlanPanel::clearRequested);

  table_ = new QTableWidget(0, 4, this);
  table_->setHorizontalHeaderLabels({tr("Point"), tr("x (mm)"), tr("y (mm)"), tr("z (mm)")});
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  connect(table_, &QTableWidget::itemSelectionChanged, this, [this] { emit selectionChanged(selectedPoint()); });
  layout->addWidget(table_, 1);
  metrics_ = new QLabel(this);
  metrics_->setWordWrap(true);
  layout->addWidget(metrics_);

  auto* arcRow = new QHBoxLayout;
  arcRow->addWidget(new QLabel(tr("Along the path"), this));
  arc_ = new QSlider(Qt::Horizontal, this);
  arc_->setRange(0, 1000);
  arc_->setToolTip(tr("The position the in-plane and needle's-eye views show"));
  arcRow->addWidget(arc_, 1);
  arcLabel_ = new QLabel(this);
  arcLabel_->setMinimumWidth(60);
  arcRow->addWidget(arcLabel_);
  layout->addLayout(arcRow);
  connect(arc_, &QSlider::valueChanged, this, [this] {
    arcLabel_->setText(tr("%1 mm").arg(arcPosition(), 0, 'f', 1));
    emit arcPositionChanged(arcPosition());
  });

  // The supports: where the foam is held (the model's fixed nodes, shown in orange in 3D).
  auto* supportsRow = new QHBoxLayout;
  supportsRow->addWidget(new QLabel(tr("Held at"), this));
  supports_ = new QComboBox(this);
  supports_->setToolTip(tr("Where the foam is fixed in the simulations: the edges or a face of its box, named in "
                           "the foam's own axes (length the longest, thickness the shortest)"));
  supports_->addItem(tr("its corner edges (the paper's clamping)"), QString());
  for (const auto& [face, text] : {std::pair{"length-", tr("its length − end face")}, {"length+", tr("its length + end face")},
                                   {"width-", tr("its width − side face")}, {"width+", tr("its width + side face")},
                                   {"thickness-", tr("its thickness − face (under it)")},
                                   {"thickness+", tr("its thickness + face")}})
    supports_->addItem(text, QString::fromLatin1(face));
  supportsRow->addWidget(supports_, 1);
  layout->addLayout(supportsRow);
  supportsInfo_ = new QLabel(this);
  supportsInfo_->setWordWrap(true);
  layout->addWidget(supportsInfo_);
  connect(supports_, QOverload<int>::of(&QComboBox::activated), this, [this](int index) {
    engine::SupportSelector s;
    const QString face = supports_->itemData(index).toString();
    if (!face.isEmpty()) {
      s.kind = engine::SupportSelector::Kind::faces;
      s.faces = {face.toStdString()};
    }
    emit supportsChosen(s);
  });

  dryRun_ = new QPushButton(tr("Dry run"), this);
  dryRun_->setToolTip(tr("Simulate the closed-loop insertion of this plan (inverse controller and an independent plant) "
                         "before any robot moves (Ctrl+R)"));
  dryRun_->setShortcut(QKeySequence(tr("Ctrl+R")));
  connect(dryRun_, &QPushButton::clicked, this, &PlanPanel::dryRunRequested);
  layout->addWidget(dryRun_);
  dryRunResult_ = new QLabel(this);
  dryRunResult_->setWordWrap(true);
  dryRunResult_->setTextFormat(Qt::RichText);
  layout->addWidget(dryRunResult_);
}

void PlanPanel::showTrajectory(const io::Case& c, const io::TrajectoryMetrics& m) {
  const int selected = selectedPoint();
  const auto& cps = c.trajectory.controlPoints;
  {
    const QSignalBlocker block(table_);
    table_->setRowCount(static_cast<int>(cps.size()));
    for (int r = 0; r < static_cast<int>(cps.size()); ++r) {
      const QString name = r == 0 ? tr("entry") : r + 1 == static_cast<int>(cps.size()) ? tr("target") : QString::number(r);
      table_->setItem(r, 0, new QTableWidgetItem(name));
      for (int a = 0; a < 3; ++a)
        table_->setItem(r, a + 1, new QTableWidgetItem(QString::number(cps[static_cast<size_t>(r)][static_cast<size_t>(a)], 'f', 2)));
    }
    if (selected >= 0 && selected < table_->rowCount()) table_->selectRow(selected);
  }
  delete_->setEnabled(!cps.empty());
  length_ = m.lengthMm;
  if (c.trajectory.curve.size() < 2) {
    metrics_->setText(tr("No trajectory yet: take it from the thread, or place at least two points."));
    dryRun_->setEnabled(false);
    dryRun_->setToolTip(tr("Needs a trajectory of at least two points"));
    return;
  }
  QString clearance = std::isinf(m.minClearanceMm) ? tr("no obstacle")
                      : m.minClearanceMm < 0      ? tr("<span style='color:#c00'>%1 mm: through obstacle %2</span>")
                                                   .arg(m.minClearanceMm, 0, 'f', 2)
                                                   .arg(m.closestObstacle + 1)
                                                   : tr("%1 mm (obstacle %2, %3 mm along the path)")
                                                   .arg(m.minClearanceMm, 0, 'f', 2)
                                                   .arg(m.closestObstacle + 1)
                                                   .arg(m.clearanceAtMm, 0, 'f', 1);
  const QString outside = c.trajectory.pointsOutsideMesh > 0
                              ? tr("<br><span style='color:#c00'>%1 curve points lie outside the mesh</span>")
                                    .arg(c.trajectory.pointsOutsideMesh)
                              : QString();
  metrics_->setText(tr("Length <b>%1 mm</b>; largest curvature <b>%2 1/mm</b> (radius %3 mm); clearance %4%5")
                        .arg(m.lengthMm, 0, 'f', 1)
                        .arg(m.maxCurvature, 0, 'f', 4)
                        .arg(m.maxCurvature > 0 ? 1.0 / m.maxCurvature : 0.0, 0, 'f', 0)
                        .arg(clearance, outside));
  metrics_->setTextFormat(Qt::RichText);
  dryRun_->setEnabled(true);
  dryRun_->setToolTip(tr("Simulate the closed-loop insertion of this plan (inverse controller and an independent plant) "
                         "before any robot moves (Ctrl+R)"));
  arcLabel_->setText(tr("%1 mm").arg(arcPosition(), 0, 'f', 1));
}

void PlanPanel::setDryRunResult(const QString& html) {
  dryRunHtml_ = html;
  dryRunOutOfDate_ = false;
  dryRunResult_->setText(html);
}

void PlanPanel::showSupports(const engine::SupportSelector& selector, int nodes, const QString& error) {
  int index = -1;
  if (selector.kind == engine::SupportSelector::Kind::cornerEdges) {
    index = 0;
  } else if (selector.kind == engine::SupportSelector::Kind::faces && selector.faces.size() == 1) {
    index = supports_->findData(QString::fromStdString(selector.faces.front()));
  }
  if (index < 0) {  // a selector the list does not offer (from a file): shown as it is, kept
    const QString other = tr("as the case file gives them (%1)").arg(QString::fromLatin1(engine::toString(selector.kind)));
    index = supports_->findData(QStringLiteral("other"));
    if (index < 0) {
      supports_->addItem(other, QStringLiteral("other"));
      index = supports_->count() - 1;
    } else {
      supports_->setItemText(index, other);
    }
  }
  const QSignalBlocker block(supports_);
  supports_->setCurrentIndex(index);
  supportsInfo_->setText(!error.isEmpty() ? tr("<span style='color:#c00'>%1</span>").arg(error)
                         : nodes == 1      ? tr("1 node fixed, in orange in the 3D view.")
                                           : tr("%1 nodes fixed, in orange in the 3D view.").arg(nodes));
}

void PlanPanel::markDryRunOutOfDate(const QString& why) {
  if (dryRunHtml_.isEmpty() || dryRunOutOfDate_) return;
  dryRunOutOfDate_ = true;
  dryRunResult_->setText(tr("<span style='color:#c00'><b>Out of date:</b> %1 since this dry run; run it again.</span><br>"
                            "<span style='color:#888'>%2</span>")
                             .arg(why, dryRunHtml_));
}

int PlanPanel::selectedPoint() const {
  const auto rows = table_->selectionModel()->selectedRows();
  return rows.isEmpty() ? -1 : rows.front().row();
}

void PlanPanel::selectPoint(int index) {
  if (index < 0) table_->clearSelection();
  else table_->selectRow(index);
}

bool PlanPanel::placementMode() const { return place_->isChecked(); }

double PlanPanel::arcPosition() const { return length_ * arc_->value() / 1000.0; }

}  // namespace needlesteer::ui
