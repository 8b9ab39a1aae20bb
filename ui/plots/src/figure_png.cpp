#include "needlesteer/ui/plots/figure_png.hpp"

#include <QApplication>
#include <QGraphicsLayout>
#include <QGraphicsScene>
#include <QPainter>
#include <QtCharts/QChart>
#include <QtCharts/QLegendMarker>
#include <QtCharts/QLineSeries>
#include <QtCharts/QScatterSeries>
#include <QtCharts/QValueAxis>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

namespace needlesteer::ui::plots {

using namespace QtCharts;
using engine::makeError;

namespace {

constexpr int kMinWidth = 240;
constexpr int kMinPanelHeight = 160;

// The command line has no QApplication: make one on the offscreen platform (no display needed). It lives
// until the process ends, as Qt expects of its application object.
engine::Status ensureApplication() {
  if (auto* existing = QCoreApplication::instance()) {
    if (!qobject_cast<QApplication*>(existing)) return makeError("plots need a QApplication, the program made a QCoreApplication");
    return {};
  }
  qputenv("QT_QPA_PLATFORM", "offscreen");
  static int argc = 1;
  static char name[] = "needlesteer-cli";
  static char* argv[] = {name, nullptr};
  // Without a desktop session Qt warns that XDG_RUNTIME_DIR is not set (and uses /tmp/runtime-<user>):
  // nothing a user of the command line can act on, so that one message is not printed.
  static QtMessageHandler previous = nullptr;
  previous = qInstallMessageHandler([](QtMsgType type, const QMessageLogContext& context, const QString& message) {
    if (message.startsWith(QStringLiteral("QStandardPaths: XDG_RUNTIME_DIR not set"))) return;
    if (previous) previous(type, context, message);
    else std::fprintf(stderr, "%s\n", qPrintable(message));
  });
  new QApplication(argc, argv);
  return {};
}

QColor qcolor(Rgb c) { return QColor(c.r, c.g, c.b); }

// The finite data range of a panel's series along x (axis 0) or y (axis 1).
std::optional<std::array<double, 2>> dataRange(const PlotPanel& p, int axis) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& s : p.series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const double v = axis == 0 ? s.x[i] : s.y[i];
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (lo > hi) return std::nullopt;
  return std::array<double, 2>{lo, hi};
}

// The axis range: the fixed one or the data's, widened by `pad`, an empty range opened around its value.
void setAxisRange(QValueAxis* axis, std::optional<std::array<double, 2>> fixed, std::optional<std::array<double, 2>> data,
                  double pad) {
  std::array<double, 2> r = fixed ? *fixed : data.value_or(std::array<double, 2>{0.0, 1.0});
  if (r[1] - r[0] <= 1e-12 * std::max(1.0, std::abs(r[0]))) {
    const double d = std::abs(r[0]) > 0.0 ? 0.1 * std::abs(r[0]) : 1.0;
    r = {r[0] - d, r[1] + d};
  }
  const double span = r[1] - r[0];
  axis->setRange(r[0] - pad * span, r[1] + pad * span);
  axis->applyNiceNumbers();
}

// One QtCharts series per run of finite points (a gap splits a line); only the first is in the legend.
std::vector<QXYSeries*> makeSeries(const PlotSeries& s) {
  std::vector<QXYSeries*> out;
  QXYSeries* current = nullptr;
  const auto start = [&] {
    QXYSeries* q = nullptr;
    if (s.style == SeriesStyle::points || s.style == SeriesStyle::rings) {
      auto* sc = new QScatterSeries();
      sc->setMarkerShape(QScatterSeries::MarkerShapeCircle);
      if (s.style == SeriesStyle::rings) {
        sc->setMarkerSize(6.0 * s.thickness + 8.0);
        sc->setBrush(Qt::NoBrush);
        sc->setPen(QPen(qcolor(s.color), s.thickness));
      } else {
        sc->setMarkerSize(3.0 * s.thickness + 3.0);
        sc->setBrush(qcolor(s.color));
        sc->setPen(QPen(qcolor(s.color), 1));
      }
      q = sc;
    } else {
      auto* line = new QLineSeries();
      line->setPen(QPen(qcolor(s.color), s.thickness, s.style == SeriesStyle::dashed ? Qt::DashLine : Qt::SolidLine,
                        Qt::RoundCap, Qt::RoundJoin));
      line->setPointsVisible(s.style == SeriesStyle::linePoints);
      q = line;
    }
    q->setName(QString::fromStdString(s.label));
    out.push_back(q);
    return q;
  };
  const bool scatter = s.style == SeriesStyle::points || s.style == SeriesStyle::rings;
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
      if (!scatter) current = nullptr;
      continue;
    }
    if (!current) current = start();
    current->append(s.x[i], s.y[i]);
  }
  return out;
}

engine::Status check(const Figure& f) {
  if (f.panels.empty()) return makeError("the figure has no panel");
  const int panelHeight = f.height / static_cast<int>(f.panels.size());
  if (f.width < kMinWidth || panelHeight < kMinPanelHeight) {
    return makeError("the figure is " + std::to_string(f.width) + " x " + std::to_string(f.height) + " pixels for " +
                     std::to_string(f.panels.size()) + " panel(s): at least " + std::to_string(kMinWidth) + " x " +
                     std::to_string(kMinPanelHeight) + " a panel");
  }
  for (const auto& p : f.panels)
    for (const auto& s : p.series)
      if (s.x.size() != s.y.size()) {
        return makeError("series '" + s.label + "' has " + std::to_string(s.x.size()) + " x values and " +
                         std::to_string(s.y.size()) + " y values");
      }
  return {};
}

QChart* makeChart(const PlotPanel& p) {
  auto* chart = new QChart();
  chart->setAnimationOptions(QChart::NoAnimation);
  chart->setBackgroundRoundness(0);
  chart->setMargins(QMargins(4, 4, 4, 4));
  chart->setTitle(QString::fromStdString(p.title));
  auto* x = new QValueAxis();
  auto* y = new QValueAxis();
  x->setTitleText(QString::fromStdString(p.xLabel));
  y->setTitleText(QString::fromStdString(p.yLabel));
  x->setLabelFormat("%g");
  y->setLabelFormat("%g");
  chart->addAxis(x, Qt::AlignBottom);
  chart->addAxis(y, Qt::AlignLeft);
  setAxisRange(x, p.xRange, dataRange(p, 0), p.xPad);
  setAxisRange(y, p.yRange, dataRange(p, 1), p.yPad);
  bool anyLabel = false;
  for (const auto& s : p.series) {
    bool first = true;
    for (QXYSeries* q : makeSeries(s)) {
      chart->addSeries(q);
      q->attachAxis(x);
      q->attachAxis(y);
      const bool inLegend = first && !s.label.empty();
      for (QLegendMarker* m : chart->legend()->markers(q)) m->setVisible(inLegend);
      anyLabel = anyLabel || inLegend;
      first = false;
    }
  }
  chart->legend()->setAlignment(Qt::AlignRight);
  chart->legend()->setVisible(anyLabel);
  return chart;
}

}  // namespace

engine::Result<RenderedFigure> renderFigure(const Figure& f) {
  if (auto st = check(f); !st) return makeError(st.error());
  if (auto st = ensureApplication(); !st) return makeError(st.error());
  RenderedFigure out;
  out.image = QImage(f.width, f.height, QImage::Format_RGB32);
  out.image.fill(Qt::white);
  QGraphicsScene scene(0, 0, f.width, f.height);
  const int n = static_cast<int>(f.panels.size());
  std::vector<QChart*> charts;
  for (int k = 0; k < n; ++k) {
    QChart* chart = makeChart(f.panels[static_cast<std::size_t>(k)]);
    scene.addItem(chart);  // the scene owns it
    const int top = k * f.height / n, bottom = (k + 1) * f.height / n;
    chart->setGeometry(QRectF(0, top, f.width, bottom - top));
    if (chart->layout()) chart->layout()->activate();
    charts.push_back(chart);
  }
  QPainter painter(&out.image);
  painter.setRenderHint(QPainter::Antialiasing);
  scene.render(&painter, QRectF(0, 0, f.width, f.height), QRectF(0, 0, f.width, f.height));
  for (int k = 0; k < n; ++k) {
    QChart* chart = charts[static_cast<std::size_t>(k)];
    const auto axes = [&](Qt::Orientation o) { return qobject_cast<QValueAxis*>(chart->axes(o).front()); };
    PanelPlacement place;
    place.plotArea = chart->mapToScene(chart->plotArea()).boundingRect();
    place.xMin = axes(Qt::Horizontal)->min();
    place.xMax = axes(Qt::Horizontal)->max();
    place.yMin = axes(Qt::Vertical)->min();
    place.yMax = axes(Qt::Vertical)->max();
    if (!dataRange(f.panels[static_cast<std::size_t>(k)], 0)) {
      painter.setPen(Qt::black);
      painter.drawText(place.plotArea, Qt::AlignCenter, QStringLiteral("no data"));
    }
    out.panels.push_back(place);
  }
  painter.end();
  return out;
}

engine::Status writeFigurePng(const Figure& f, const std::string& path) {
  auto r = renderFigure(f);
  if (!r) return makeError(r.error());
  if (!r->image.convertToFormat(QImage::Format_RGB888).save(QString::fromStdString(path), "PNG")) {
    return makeError("cannot write the plot '" + path + "'");
  }
  return {};
}

}  // namespace needlesteer::ui::plots
