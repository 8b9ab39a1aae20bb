// Figures rendered by QtCharts offscreen, as the command line does (no QApplication: renderFigure makes one
// on the offscreen platform). The pictures are checked for what they show: a known line where the chart's
// own placement puts its data, gaps left empty, the legend, the paper's reference line, stuck and failed
// runs ringed in their colours and reached ones not; and the figures of the closed-loop report built from
// known samples (values in mm by hand).
#include "needlesteer/ui/plots/figure_png.hpp"

#include <gtest/gtest.h>

#include <QImage>
#include <cmath>
#include <numbers>

#include "../io/temp_dir.hpp"
#include "needlesteer/ui/plots/closed_loop_figures.hpp"

using namespace needlesteer;
using namespace needlesteer::ui::plots;

namespace {

bool closeTo(QRgb p, Rgb c, int tolerance = 60) {
  return std::abs(qRed(p) - c.r) + std::abs(qGreen(p) - c.g) + std::abs(qBlue(p) - c.b) <= tolerance;
}

// A thin grey line (the references and the foam's outline, 1 pixel of 127 grey): antialiased across two
// rows it is 191 grey in each, while the grid is lighter than 230 and the text darker than 90.
bool greyLine(QRgb p) {
  return std::abs(qRed(p) - qGreen(p)) < 10 && std::abs(qGreen(p) - qBlue(p)) < 10 && qRed(p) > 90 && qRed(p) < 215;
}

// Some pixel within `radius` of `at` satisfies `pred`.
template <typename Pred>
bool nearWhere(const QImage& im, QPointF at, int radius, Pred pred) {
  const int cx = static_cast<int>(std::lround(at.x())), cy = static_cast<int>(std::lround(at.y()));
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) {
      const int x = cx + dx, y = cy + dy;
      if (x >= 0 && y >= 0 && x < im.width() && y < im.height() && pred(im.pixel(x, y))) return true;
    }
  return false;
}

// Some pixel within `radius` of `at` is close to `c`.
bool near(const QImage& im, QPointF at, int radius, Rgb c) {
  return nearWhere(im, at, radius, [c](QRgb p) { return closeTo(p, c); });
}

// The share of the pixels on a circle of radius r around `at` that are close to `c`.
double ringShare(const QImage& im, QPointF at, double r, Rgb c) {
  int hits = 0;
  const int n = 72;
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * std::numbers::pi * i / n;
    bool hit = false;
    for (double dr : {-1.5, -0.5, 0.5, 1.5}) {
      const int x = static_cast<int>(std::lround(at.x() + (r + dr) * std::cos(t)));
      const int y = static_cast<int>(std::lround(at.y() + (r + dr) * std::sin(t)));
      if (x >= 0 && y >= 0 && x < im.width() && y < im.height() && closeTo(im.pixel(x, y), c)) hit = true;
    }
    hits += hit ? 1 : 0;
  }
  return static_cast<double>(hits) / n;
}

constexpr Rgb kBlue{0, 0, 255}, kBlack{0, 0, 0}, kPurple{148, 103, 189};

Figure lineFigure(std::vector<double> y) {
  Figure f;
  f.width = 640;
  f.height = 480;
  PlotPanel p;
  p.title = "y = x";
  p.xLabel = "x [mm]";
  p.yLabel = "y [mm]";
  PlotSeries line{"y = x", {}, std::move(y), kBlue, SeriesStyle::line, 3};
  for (std::size_t i = 0; i < line.y.size(); ++i) line.x.push_back(static_cast<double>(i));
  p.series.push_back(line);
  f.panels.push_back(p);
  return f;
}

}  // namespace

TEST(FigurePng, AStraightLineLandsWhereTheChartPlacesItsData) {
  const Figure f = lineFigure({0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10});
  auto r = renderFigure(f);
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_EQ(r->image.width(), 640);
  ASSERT_EQ(r->image.height(), 480);
  ASSERT_EQ(r->panels.size(), 1u);
  const PanelPlacement& pl = r->panels[0];
  // 0 … 10 is already round: the axes keep it.
  EXPECT_DOUBLE_EQ(pl.xMin, 0.0);
  EXPECT_DOUBLE_EQ(pl.xMax, 10.0);
  EXPECT_DOUBLE_EQ(pl.yMin, 0.0);
  EXPECT_DOUBLE_EQ(pl.yMax, 10.0);
  // The plot area is inside the picture, with room for tick labels and titles on the left and below, and
  // the legend on the right.
  EXPECT_GT(pl.plotArea.left(), 30.0);
  EXPECT_LT(pl.plotArea.bottom(), 480.0 - 30.0);
  EXPECT_LT(pl.plotArea.right(), 640.0 - 50.0);
  EXPECT_GT(pl.plotArea.width(), 250.0);
  EXPECT_GT(pl.plotArea.height(), 250.0);
  for (double v : {1.0, 2.5, 5.0, 7.5, 9.0}) {
    EXPECT_TRUE(near(r->image, pl.pixel(v, v), 2, kBlue)) << "no line at (" << v << ", " << v << ")";
    // Off the line (y = x ± 2.5 data units, ≥ 60 pixels away) there is no blue.
    EXPECT_FALSE(near(r->image, pl.pixel(v, std::min(10.0, v + 2.5)), 4, kBlue));
    EXPECT_FALSE(near(r->image, pl.pixel(v, std::max(0.0, v - 2.5)), 4, kBlue));
  }
  // The legend's sample of the series lies right of the plot area; tick labels (dark text) below it.
  bool legend = false;
  for (int x = static_cast<int>(pl.plotArea.right()) + 8; x < 640 && !legend; ++x)
    for (int y = 0; y < 480 && !legend; ++y) legend = closeTo(r->image.pixel(x, y), kBlue);
  EXPECT_TRUE(legend);
  int dark = 0;
  for (int y = static_cast<int>(pl.plotArea.bottom()) + 3; y < static_cast<int>(pl.plotArea.bottom()) + 25; ++y)
    for (int x = static_cast<int>(pl.plotArea.left()); x < static_cast<int>(pl.plotArea.right()); ++x)
      dark += closeTo(r->image.pixel(x, y), kBlack, 200) ? 1 : 0;
  EXPECT_GT(dark, 30) << "no tick labels under the x axis";
}

TEST(FigurePng, NonFiniteValuesAreGapsAndAnEmptyPanelSaysSo) {
  const double nan = std::nan("");
  auto r = renderFigure(lineFigure({0, 1, 2, 3, nan, nan, nan, 7, 8, 9, 10}));
  ASSERT_TRUE(r.ok()) << r.error();
  const PanelPlacement& pl = r->panels[0];
  EXPECT_TRUE(near(r->image, pl.pixel(2, 2), 2, kBlue));
  EXPECT_TRUE(near(r->image, pl.pixel(8, 8), 2, kBlue));
  EXPECT_FALSE(near(r->image, pl.pixel(5, 5), 6, kBlue)) << "a line drawn across the gap";

  auto empty = renderFigure(lineFigure({nan, INFINITY, nan}));
  ASSERT_TRUE(empty.ok()) << empty.error();
  const QRectF area = empty->panels[0].plotArea;
  int dark = 0;  // the words "no data" in the middle of the plot area
  for (int y = static_cast<int>(area.center().y()) - 10; y < static_cast<int>(area.center().y()) + 10; ++y)
    for (int x = static_cast<int>(area.center().x()) - 40; x < static_cast<int>(area.center().x()) + 40; ++x)
      dark += closeTo(empty->image.pixel(x, y), kBlack, 200) ? 1 : 0;
  EXPECT_GT(dark, 20);
}

TEST(FigurePng, PanelsShareTheHeightTopToBottom) {
  Figure f;
  f.width = 800;
  f.height = 900;
  f.panels.resize(2);
  f.panels[0].series.push_back({"", {0, 1}, {0, 1}, kBlue, SeriesStyle::line, 2});
  f.panels[1].series.push_back({"", {0, 1}, {5, 6}, kBlue, SeriesStyle::line, 2});
  auto r = renderFigure(f);
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_EQ(r->panels.size(), 2u);
  EXPECT_GT(r->panels[0].plotArea.top(), 0.0);
  EXPECT_LT(r->panels[0].plotArea.bottom(), 450.0);
  EXPECT_GT(r->panels[1].plotArea.top(), 450.0);
  EXPECT_LT(r->panels[1].plotArea.bottom(), 900.0);
  EXPECT_TRUE(near(r->image, r->panels[1].pixel(0.5, 5.5), 2, kBlue));
}

TEST(FigurePng, ErrorsNameTheSeriesOrTheFile) {
  test::TempDir dir("figure_errors");
  Figure f = lineFigure({0, 1, 2});
  f.panels[0].series[0].x.push_back(3);
  f.panels[0].series[0].label = "tip error";
  auto st = writeFigurePng(f, (dir / "a.png").string());
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().find("'tip error'"), std::string::npos) << st.error();
  f.panels[0].series[0].y.push_back(3);
  const std::string bad = (dir / "missing_folder" / "b.png").string();
  st = writeFigurePng(f, bad);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().find(bad), std::string::npos) << st.error();
  Figure tiny = f;
  tiny.width = 200;
  tiny.height = 100;
  EXPECT_FALSE(writeFigurePng(tiny, (dir / "c.png").string()).ok());
  EXPECT_FALSE(writeFigurePng(Figure{}, (dir / "d.png").string()).ok());
  // A written file is the PNG of the rendered picture.
  const std::string good = (dir / "e.png").string();
  ASSERT_TRUE(writeFigurePng(f, good).ok());
  QImage back(QString::fromStdString(good));
  ASSERT_FALSE(back.isNull());
  EXPECT_EQ(back.width(), 640);
  EXPECT_EQ(back.height(), 480);
}

TEST(ClosedLoopFigures, TheFiguresHoldTheSamplesInMillimetres) {
  engine::ClosedLoopReport r;
  for (int i = 0; i < 5; ++i) {
    engine::ClosedLoopSample s;
    s.command = i;
    s.inserted = i > 0;  // the first sample is before puncture: not in the error plot
    s.depth = 0.01 * i;
    s.tipError = 0.0002 * i;
    s.plantTip = engine::Vec3(0.01 * i, 0.03 + 0.001 * i, 0.005);
    r.samples.push_back(s);
  }
  r.meanError = 0.0005;
  const Figure e = errorDepthFigure(r);
  ASSERT_EQ(e.panels.size(), 1u);
  const PlotSeries& err = e.panels[0].series.front();
  EXPECT_EQ(err.label, "tip error");
  ASSERT_EQ(err.x.size(), 4u);
  EXPECT_DOUBLE_EQ(err.x[0], 10.0);
  EXPECT_DOUBLE_EQ(err.y[3], 0.8);
  EXPECT_EQ(e.panels[0].series[1].label, "mean 0.500 mm");

  // The picture: the paper's mean (0.75 mm, §VI-A) drawn in grey across the depths, the errors in blue.
  auto im = renderFigure(e);
  ASSERT_TRUE(im.ok()) << im.error();
  const PanelPlacement& pl = im->panels[0];
  for (double depth : {12.0, 25.0, 38.0}) EXPECT_TRUE(nearWhere(im->image, pl.pixel(depth, 0.75), 2, greyLine)) << depth;
  EXPECT_FALSE(nearWhere(im->image, pl.pixel(25.0, 0.68), 2, greyLine));
  EXPECT_TRUE(near(im->image, pl.pixel(30.0, 0.6), 2, Rgb{31, 119, 180}));

  engine::Scenario sc = engine::paperScenario();
  const PathsPlotData d = pathsPlotData(r, sc);
  ASSERT_TRUE(d.foamBox.has_value());
  // The paper's foam: 120 × 60 × 10 mm.
  EXPECT_NEAR(((*d.foamBox)[1] - (*d.foamBox)[0]).x(), 0.120, 1e-9);
  EXPECT_NEAR(((*d.foamBox)[1] - (*d.foamBox)[0]).y(), 0.060, 1e-9);
  EXPECT_NEAR(((*d.foamBox)[1] - (*d.foamBox)[0]).z(), 0.010, 1e-9);
  EXPECT_EQ(d.tipPath.size(), 5u);
  const Figure paths = pathsFigure(d);
  ASSERT_EQ(paths.panels.size(), 2u);
  const auto series = [](const PlotPanel& p, const std::string& label) -> const PlotSeries* {
    for (const auto& s : p.series)
      if (s.label == label) return &s;
    return nullptr;
  };
  const PlotSeries* tipTop = series(paths.panels[0], "plant tip path");
  const PlotSeries* tipFront = series(paths.panels[1], "plant tip path");
  ASSERT_TRUE(tipTop && tipFront);
  EXPECT_DOUBLE_EQ(tipTop->y[2], 32.0);    // y [mm] in the top view
  EXPECT_DOUBLE_EQ(tipFront->y[2], 5.0);   // z [mm] in the front view
  ASSERT_TRUE(series(paths.panels[0], "obstacle"));
  ASSERT_TRUE(series(paths.panels[0], "desired (rest)"));
  auto pim = renderFigure(paths);
  ASSERT_TRUE(pim.ok()) << pim.error();
  // The foam's outline: its corner (0, 0) mm in the top view, (120, 10) mm in the front view.
  EXPECT_TRUE(nearWhere(pim->image, pim->panels[0].pixel(0.0, 0.0), 2, greyLine));
  EXPECT_TRUE(nearWhere(pim->image, pim->panels[1].pixel(120.0, 10.0), 2, greyLine));
  EXPECT_FALSE(nearWhere(pim->image, pim->panels[1].pixel(90.0, 7.0), 2, greyLine));
}

TEST(ClosedLoopFigures, TheSweepRingsStuckRunsInBlackAndFailedOnesInPurple) {
  const Figure sw = sweepFigure("d_n", {{0.040, 0.001, 0.002, "reached"}, {0.005, 0.0005, 0.0009, "stuck"},
                                        {0.020, 0.0007, 0.0011, "plant_failed"}, {0.010, 0.0006, 0.001, "failed"}});
  const PlotSeries& mean = sw.panels[0].series[0];
  ASSERT_EQ(mean.x.size(), 4u);
  EXPECT_DOUBLE_EQ(mean.x[0], 5.0);  // sorted, in mm
  EXPECT_DOUBLE_EQ(mean.y[3], 1.0);
  EXPECT_EQ(sw.panels[0].xLabel, "d_n [mm]");
  ASSERT_EQ(sw.panels[0].series.size(), 4u);

  auto im = renderFigure(sw);
  ASSERT_TRUE(im.ok()) << im.error();
  const PanelPlacement& pl = im->panels[0];
  // The rings are hollow circles of radius (6 · 2 + 8) / 2 = 10 pixels around the run's mean error.
  const double ring = 10.0;
  EXPECT_GT(ringShare(im->image, pl.pixel(5.0, 0.5), ring, kBlack), 0.6) << "the stuck run is not ringed";
  EXPECT_GT(ringShare(im->image, pl.pixel(10.0, 0.6), ring, kPurple), 0.6) << "the failed run is not ringed";
  EXPECT_GT(ringShare(im->image, pl.pixel(20.0, 0.7), ring, kPurple), 0.6) << "the plant_failed run is not ringed";
  EXPECT_LT(ringShare(im->image, pl.pixel(40.0, 1.0), ring, kBlack), 0.1) << "the reached run is ringed";
  EXPECT_LT(ringShare(im->image, pl.pixel(40.0, 1.0), ring, kPurple), 0.1) << "the reached run is ringed";
  EXPECT_LT(ringShare(im->image, pl.pixel(5.0, 0.5), ring, kPurple), 0.1) << "the stuck run is ringed as failed";
}
