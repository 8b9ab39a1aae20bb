#include "needlesteer/ui/mesh_panel.hpp"

#include <QBarCategoryAxis>
#include <QBarSeries>
#include <QBarSet>
#include <QChart>
#include <QChartView>
#include <QCheckBox>
#include <QComboBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QValueAxis>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

namespace needlesteer::ui {

using namespace QtCharts;

MeshPanel::MeshPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  mesher_ = new QComboBox(this);
  mesher_->addItem(tr("Box: structured, the paper's mesh"));
  mesher_->addItem(tr("CGAL: from the labels"));
  mesher_->setToolTip(tr("The box mesher splits the foam's bounds into hexahedra of 6 tetrahedra; CGAL meshes the labelled tissue"));
  form->addRow(tr("Mesher"), mesher_);
  targetTets_ = new QSpinBox(this);
  targetTets_->setRange(2500, 50000);
  targetTets_->setSingleStep(500);
  targetTets_->setToolTip(tr("The element count CGAL aims at"));
  form->addRow(tr("Target elements"), targetTets_);
  auto* cellsRow = new QHBoxLayout;
  for (int a = 0; a < 3; ++a) {
    cells_[a] = new QSpinBox(this);
    cells_[a]->setRange(1, 200);
    cells_[a]->setToolTip(tr("Hexahedra along x, y and z (6 tetrahedra each); 24 × 6 × 3 gives the paper's 2592"));
    cellsRow->addWidget(cells_[a]);
  }
  form->addRow(tr("Box cells"), cellsRow);
  layout->addLayout(form);
  auto updateEnabled = [this] {
    const bool cgal = mesher_->currentIndex() == 1;
    targetTets_->setEnabled(cgal);
    for (auto* c : cells_) c->setEnabled(!cgal);
  };
  connect(mesher_, qOverload<int>(&QComboBox::currentIndexChanged), this, updateEnabled);
  setParameters(io::CaseParameters{});
  updateEnabled();
  mesh_ = new QPushButton(tr("Mesh the tissue"), this);
  mesh_->setToolTip(tr("Tetrahedra, the tissue's surface, and the hand-over to the simulation (Ctrl+M)"));
  mesh_->setShortcut(QKeySequence(tr("Ctrl+M")));
  connect(mesh_, &QPushButton::clicked, this, &MeshPanel::meshRequested);
  layout->addWidget(mesh_);
  colour_ = new QCheckBox(tr("Colour the 3D mesh by quality (smallest dihedral angle)"), this);
  colour_->setChecked(true);
  connect(colour_, &QCheckBox::toggled, this, &MeshPanel::colouringChanged);
  layout->addWidget(colour_);
  quality_ = new QLabel(this);
  quality_->setWordWrap(true);
  layout->addWidget(quality_);

  bars_ = new QBarSet(tr("angles"));
  bars_->setColor(QColor(70, 130, 180));
  auto* series = new QBarSeries;
  series->append(bars_);
  auto* chart = new QChart;
  chart->addSeries(series);
  chart->setTitle(tr("Dihedral angles (all 6 of every element)"));
  chart->legend()->hide();
  auto* x = new QBarCategoryAxis;
  QStringList bins;
  for (int b = 0; b < 18; ++b) bins << QString::number(b * 10);
  x->append(bins);
  x->setTitleText(tr("degrees (bin start)"));
  chart->addAxis(x, Qt::AlignBottom);
  series->attachAxis(x);
  auto* y = new QValueAxis;
  y->setLabelFormat(QStringLiteral("%d"));
  chart->addAxis(y, Qt::AlignLeft);
  series->attachAxis(y);
  chart_ = new QChartView(chart, this);
  chart_->setRenderHint(QPainter::Antialiasing);
  chart_->setMinimumHeight(220);
  layout->addWidget(chart_, 1);
}

io::CaseParameters MeshPanel::parameters(io::CaseParameters p) const {
  p.cgalMesher = mesher_->currentIndex() == 1;
  p.targetTets = targetTets_->value();
  for (int a = 0; a < 3; ++a) p.boxCells[static_cast<size_t>(a)] = cells_[a]->value();
  return p;
}

void MeshPanel::setParameters(const io::CaseParameters& p) {
  mesher_->setCurrentIndex(p.cgalMesher ? 1 : 0);
  targetTets_->setValue(p.targetTets);
  for (int a = 0; a < 3; ++a) cells_[a]->setValue(p.boxCells[static_cast<size_t>(a)]);
}

bool MeshPanel::colourByQuality() const { return colour_->isChecked(); }

void MeshPanel::showQuality(const io::MeshQuality* q) {
  bars_->remove(0, bars_->count());
  if (q == nullptr) {
    quality_->clear();
    return;
  }
  quality_->setText(tr("<b>%1 tetrahedra</b> on %2 nodes, %3 mm³<br>dihedral angles %4° … %5°<br>"
                       "radius-edge ratio %6 … %7 (mean %8; regular: 0.61)")
                        .arg(q->tets)
                        .arg(q->nodes)
                        .arg(q->totalVolume * 1e9, 0, 'f', 0)
                        .arg(q->minDihedralDeg, 0, 'f', 1)
                        .arg(q->maxDihedralDeg, 0, 'f', 1)
                        .arg(q->minRadiusEdge, 0, 'f', 2)
                        .arg(q->maxRadiusEdge, 0, 'f', 2)
                        .arg(q->meanRadiusEdge, 0, 'f', 2));
  int top = 1;
  for (int n : q->dihedralHistogram) {
    bars_->append(n);
    top = std::max(top, n);
  }
  if (auto axes = chart_->chart()->axes(Qt::Vertical); !axes.isEmpty()) axes.front()->setRange(0, top * 1.05);
}

std::vector<double> MeshPanel::histogramValues() const {
  std::vector<double> out;
  for (int i = 0; i < bars_->count(); ++i) out.push_back(bars_->at(i));
  return out;
}

std::vector<double> minDihedralPerTet(const engine::TetMesh& mesh) {
  std::vector<double> out;
  out.reserve(mesh.tets.size());
  // The dihedral angle at edge (a, b) is the angle between the faces (a, b, c) and (a, b, d), measured
  // around the edge: between the components of c − a and d − a perpendicular to it.
  static constexpr int kEdges[6][4] = {{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2}, {1, 2, 0, 3}, {1, 3, 0, 2}, {2, 3, 0, 1}};
  for (const auto& t : mesh.tets) {
    double smallest = 180.0;
    for (const auto& e : kEdges) {
      const engine::Vec3& a = mesh.nodes[static_cast<size_t>(t[static_cast<size_t>(e[0])])];
      const engine::Vec3 axis = (mesh.nodes[static_cast<size_t>(t[static_cast<size_t>(e[1])])] - a).normalized();
      engine::Vec3 u = mesh.nodes[static_cast<size_t>(t[static_cast<size_t>(e[2])])] - a;
      engine::Vec3 w = mesh.nodes[static_cast<size_t>(t[static_cast<size_t>(e[3])])] - a;
      u -= u.dot(axis) * axis;
      w -= w.dot(axis) * axis;
      const double c = std::clamp(u.normalized().dot(w.normalized()), -1.0, 1.0);
      smallest = std::min(smallest, std::acos(c) * 180.0 / M_PI);
    }
    out.push_back(smallest);
  }
  return out;
}

}  // namespace needlesteer::ui
