#include "needlesteer/ui/guide_plots.hpp"

#include <QHBoxLayout>
#include <QtCharts/QChart>
#include <QtCharts/QChartView>
#include <QtCharts/QLineSeries>
#include <QtCharts/QValueAxis>
#include <algorithm>

namespace needlesteer::ui {

using namespace QtCharts;

namespace {
constexpr double kMm = 1000.0;
constexpr int kMaxPoints = 20000;  // per series: a long session keeps its last part
}  // namespace

GuidePlots::GuidePlots(QWidget* parent) : QWidget(parent) {
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  charts_[0] = makeChart(tr("Tip error"), tr("depth (mm)"), tr("error (mm)"));
  charts_[1] = makeChart(tr("Controller rate"), tr("time (s)"), tr("commands / s"));
  charts_[2] = makeChart(tr("Constraint forces"), tr("time (s)"), tr("force (N)"));
  const QString names[5] = {tr("tip error"), tr("commands/s"), tr("controller |λ|"), tr("plant |λ|"), tr("tip contact")};
  const int chartOf[5] = {0, 1, 2, 2, 2};
  for (int i = 0; i < 5; ++i) {
    auto* s = new QLineSeries(this);
    s->setName(names[i]);
    Chart& c = charts_[static_cast<size_t>(chartOf[i])];
    c.chart->addSeries(s);
    s->attachAxis(c.x);
    s->attachAxis(c.y);
    series_[static_cast<size_t>(i)] = s;
  }
  charts_[0].chart->legend()->hide();
  charts_[1].chart->legend()->hide();
  for (Chart& c : charts_) {
    auto* view = new QChartView(c.chart, this);
    view->setRenderHint(QPainter::Antialiasing);
    view->setMinimumSize(200, 150);
    layout->addWidget(view);
  }
}

GuidePlots::Chart GuidePlots::makeChart(const QString& title, const QString& xTitle, const QString& yTitle) {
  Chart c;
  c.chart = new QChart();
  c.chart->setTitle(title);
  c.chart->setMargins(QMargins(2, 2, 2, 2));
  c.x = new QValueAxis(c.chart);
  c.y = new QValueAxis(c.chart);
  c.x->setTitleText(xTitle);
  c.y->setTitleText(yTitle);
  c.x->setRange(0, 1);
  c.y->setRange(0, 1);
  c.chart->addAxis(c.x, Qt::AlignBottom);
  c.chart->addAxis(c.y, Qt::AlignLeft);
  return c;
}

// Axes only grow (nice round steps), so the picture does not jump from frame to frame.
void GuidePlots::grow(Chart& c, double x, double y) {
  auto nice = [](double v) {
    double step = 1e-6;
    while (step * 10 < v) step *= 10;
    for (double m : {1.0, 2.0, 5.0, 10.0})
      if (m * step >= v) return m * step;
    return 10 * step;
  };
  if (x > c.xMax) {
    c.xMax = nice(x * 1.05);
    c.x->setRange(0, c.xMax);
  }
  if (y > c.yMax) {
    c.yMax = nice(y * 1.1);
    c.y->setRange(0, c.yMax);
  }
}

void GuidePlots::append(const std::vector<io::GuidancePlotPoint>& points) {
  if (points.empty()) return;
  QList<QPointF> add[5];
  for (const auto& p : points) {
    if (p.inserted) add[0].append({p.depth * kMm, p.tipError * kMm});
    add[1].append({p.time, p.commandsPerSecond});
    add[2].append({p.time, p.controllerForce});
    add[3].append({p.time, p.plantForce});
    add[4].append({p.time, p.contactForce});
    if (p.inserted) grow(charts_[0], p.depth * kMm, p.tipError * kMm);
    grow(charts_[1], p.time, p.commandsPerSecond);
    grow(charts_[2], p.time, std::max({p.controllerForce, p.plantForce, p.contactForce}));
  }
  for (int i = 0; i < 5; ++i) {
    QLineSeries* s = series_[static_cast<size_t>(i)];
    if (add[i].isEmpty()) continue;
    s->append(add[i]);
    if (s->count() > kMaxPoints) s->removePoints(0, s->count() - kMaxPoints);
  }
  count_ += static_cast<int>(points.size());
}

void GuidePlots::clear() {
  for (QLineSeries* s : series_) s->clear();
  for (Chart& c : charts_) {
    c.xMax = c.yMax = 0;
    c.x->setRange(0, 1);
    c.y->setRange(0, 1);
  }
  count_ = 0;
}

}  // namespace needlesteer::ui
