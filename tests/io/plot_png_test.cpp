// Offscreen PNG plots: nice tick numbers against hand-computed values, a known line drawn where the documented
// axis mapping puts it (read back by OpenCV's PNG decoder), errors naming the series or the file, and the
// figures of the closed-loop report built from known samples.
#include "needlesteer/io/plot_png.hpp"

#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "needlesteer/io/closed_loop_plots.hpp"

using namespace needlesteer;
using namespace needlesteer::io;

namespace {

void expectTicks(const std::vector<double>& got, const std::vector<double>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-12 * std::max(1.0, std::abs(want[i])));
}

bool isBlue(Rgb c) { return c.b > 180 && c.r < 90 && c.g < 90; }

// Some pixel within `radius` of (x, y) satisfies `pred`.
template <typename Pred>
bool near(const RgbImage& im, double x, double y, int radius, Pred pred) {
  const int cx = static_cast<int>(std::lround(x)), cy = static_cast<int>(std::lround(y));
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) {
      const int px = cx + dx, py = cy + dy;
      if (px >= 0 && py >= 0 && px < im.width && py < im.height && pred(im.at(px, py))) return true;
    }
  return false;
}

}  // namespace

TEST(PlotTicks, NiceNumbersByHand) {
  // 83 / 5 = 16.6 → 1.66 × 10 rounds to 2 × 10.
  EXPECT_DOUBLE_EQ(niceStep(0, 83), 20.0);
  expectTicks(niceTicks(0, 83), {0, 20, 40, 60, 80});
  const AxisRange a = niceAxis(0, 83);
  EXPECT_DOUBLE_EQ(a.min, 0.0);
  EXPECT_DOUBLE_EQ(a.max, 100.0);
  EXPECT_DOUBLE_EQ(a.step, 20.0);
  // 4 / 5 = 0.8 → 10 × 10⁻¹ = 1.
  expectTicks(niceTicks(-1.3, 2.7), {-1, 0, 1, 2});
  const AxisRange b = niceAxis(-1.3, 2.7);
  EXPECT_DOUBLE_EQ(b.min, -2.0);
  EXPECT_DOUBLE_EQ(b.max, 3.0);
  // 0.0037 / 5 = 0.00074 → 7.4 × 10⁻⁴ rounds to 10 × 10⁻⁴.
  expectTicks(niceTicks(0.0012, 0.0049), {0.002, 0.003, 0.004});
  // 1 / 4 = 0.25 → 2.5 rounds to 2.
  EXPECT_NEAR(niceStep(0, 1, 5), 0.2, 1e-15);
  // 1300 ± 20 %: 520 / 5 = 104 → 1.04 × 10² → 100.
  expectTicks(niceTicks(1040, 1560), {1100, 1200, 1300, 1400, 1500});
  // One value: widened by 10 % of it (4.5 … 5.5), step 0.2, axis 4.4 … 5.6.
  const AxisRange c = niceAxis(5, 5);
  EXPECT_NEAR(c.step, 0.2, 1e-15);
  EXPECT_NEAR(c.min, 4.4, 1e-12);
  EXPECT_NEAR(c.max, 5.6, 1e-12);
  // Zero alone: ±1.
  const AxisRange z = niceAxis(0, 0);
  EXPECT_NEAR(z.min, -1.0, 1e-12);
  EXPECT_NEAR(z.max, 1.0, 1e-12);
}

TEST(PlotPng, StraightLineLandsOnTheDocumentedPixels) {
  test::TempDir dir("plot_line");
  Figure f;
  f.width = 640;
  f.height = 480;
  PlotPanel p;
  p.title = "y = x";
  p.xLabel = "x [mm]";
  p.yLabel = "y [mm]";
  PlotSeries line{"y = x", {}, {}, Rgb{0, 0, 255}, SeriesStyle::line, 3};
  for (int i = 0; i <= 10; ++i) {
    line.x.push_back(i);
    line.y.push_back(i);
  }
  p.series.push_back(line);
  f.panels.push_back(p);
  const std::string path = (dir / "line.png").string();
  ASSERT_TRUE(writePlotPng(f, path).ok());
  auto im = readImageRgb(path);
  ASSERT_TRUE(im.ok()) << im.error();
  EXPECT_EQ(im->width, 640);
  EXPECT_EQ(im->height, 480);

  // The mapping of plot_png.hpp by hand: a legend, so the plot area is columns 80 … 640 − 1 − 230 = 409 and
  // rows 36 … 480 − 1 − 56 = 423; the data 0 … 10 gives the axis 0 … 10 (step 2) on both axes.
  auto fr = plotFrame(f, 0);
  ASSERT_TRUE(fr.ok());
  EXPECT_EQ(fr->left, 80);
  EXPECT_EQ(fr->right, 409);
  EXPECT_EQ(fr->top, 36);
  EXPECT_EQ(fr->bottom, 423);
  EXPECT_DOUBLE_EQ(fr->x.min, 0.0);
  EXPECT_DOUBLE_EQ(fr->x.max, 10.0);
  EXPECT_DOUBLE_EQ(fr->y.max, 10.0);
  const auto px = [](double x) { return 80.0 + x / 10.0 * (409 - 80); };
  const auto py = [](double y) { return 423.0 - y / 10.0 * (423 - 36); };
  for (double v : {1.0, 2.5, 5.0, 7.5, 9.0}) {
    EXPECT_TRUE(isBlue(im->at(static_cast<int>(std::lround(px(v))), static_cast<int>(std::lround(py(v))))))
        << "no line at (" << v << ", " << v << ")";
    // Off the line (y = x ± 2.5 data units, ≥ 80 pixels away) there is no blue.
    EXPECT_FALSE(near(*im, px(v), py(std::min(10.0, v + 2.5)), 4, isBlue));
    EXPECT_FALSE(near(*im, px(v), py(std::max(0.0, v - 2.5)), 4, isBlue));
  }
  // Not blank: axes, text and the line in several colours; the frame is black at its corners.
  std::set<int> colours;
  std::size_t dark = 0;
  for (int y = 0; y < im->height; ++y)
    for (int x = 0; x < im->width; ++x) {
      const Rgb c = im->at(x, y);
      colours.insert(c.r << 16 | c.g << 8 | c.b);
      if (c.r < 100 && c.g < 100 && c.b < 100) ++dark;
    }
  EXPECT_GT(colours.size(), 10u);
  EXPECT_GT(dark, 1500u);
  EXPECT_TRUE(near(*im, 80, 423, 0, [](Rgb c) { return c.r < 60 && c.g < 60 && c.b < 60; }));
  EXPECT_TRUE(near(*im, 409, 36, 0, [](Rgb c) { return c.r < 60 && c.g < 60 && c.b < 60; }));
  // Tick labels under the x ticks 0 … 10 (dark text within 30 pixels below the axis), the legend's line
  // sample right of the plot area.
  for (double t : {0.0, 4.0, 10.0}) {
    bool text = false;
    for (int y = 430; y < 455 && !text; ++y) text = near(*im, px(t), y, 6, [](Rgb c) { return c.r < 80 && c.g < 80 && c.b < 80; });
    EXPECT_TRUE(text) << "no tick label under x = " << t;
  }
  EXPECT_TRUE(near(*im, 409 + 14 + 14, 36 + 12, 1, isBlue));
}

TEST(PlotPng, SeveralPanelsSplitTheHeight) {
  Figure f;
  f.width = 800;
  f.height = 900;
  f.panels.resize(2);
  f.panels[1].series.push_back({"", {0, 1}, {0, 1}, Rgb{}, SeriesStyle::line, 1});
  auto top = plotFrame(f, 0), bottom = plotFrame(f, 1);
  ASSERT_TRUE(top.ok() && bottom.ok());
  EXPECT_EQ(top->top, 36);
  EXPECT_EQ(top->bottom, 450 - 1 - 56);
  EXPECT_EQ(bottom->top, 450 + 36);
  EXPECT_EQ(bottom->bottom, 900 - 1 - 56);
  EXPECT_EQ(bottom->right, 800 - 1 - 20);  // no labelled series: no legend
  EXPECT_FALSE(plotFrame(f, 2).ok());
}

TEST(PlotPng, ErrorsNameTheSeriesOrTheFile) {
  test::TempDir dir("plot_errors");
  Figure f;
  PlotPanel p;
  p.series.push_back({"tip error", {0, 1, 2}, {0, 1}, Rgb{}, SeriesStyle::line, 1});
  f.panels.push_back(p);
  auto st = writePlotPng(f, (dir / "a.png").string());
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().find("'tip error'"), std::string::npos) << st.error();
  f.panels[0].series[0].y.push_back(2);
  const std::string bad = (dir / "missing_folder" / "b.png").string();
  st = writePlotPng(f, bad);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().find(bad), std::string::npos) << st.error();
  Figure tiny = f;
  tiny.width = 200;
  tiny.height = 100;
  EXPECT_FALSE(writePlotPng(tiny, (dir / "c.png").string()).ok());
  EXPECT_FALSE(writePlotPng(Figure{}, (dir / "d.png").string()).ok());
  EXPECT_FALSE(readImageRgb((dir / "none.png").string()).ok());
  // Non-finite values are gaps, and a panel without data still renders (it says "no data").
  Figure gaps = f;
  gaps.panels[0].series[0].y = {NAN, INFINITY, NAN};
  EXPECT_TRUE(writePlotPng(gaps, (dir / "e.png").string()).ok());
}

TEST(ClosedLoopPlots, FiguresShowTheSamplesInMillimetres) {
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

  const Figure sw = sweepFigure("d_n", {{0.040, 0.001, 0.002, "reached"}, {0.005, 0.0005, 0.0009, "stuck"},
                                        {0.020, 0.0007, 0.0011, "plant_failed"}, {0.010, 0.0006, 0.001, "failed"}});
  const PlotSeries& mean = sw.panels[0].series[0];
  ASSERT_EQ(mean.x.size(), 4u);
  EXPECT_DOUBLE_EQ(mean.x[0], 5.0);  // sorted, in mm
  EXPECT_DOUBLE_EQ(mean.y[3], 1.0);
  EXPECT_EQ(sw.panels[0].xLabel, "d_n [mm]");
  ASSERT_EQ(sw.panels[0].series.size(), 4u);
  const PlotSeries* stuck = series(sw.panels[0], "stuck");
  const PlotSeries* failed = series(sw.panels[0], "failed");
  ASSERT_TRUE(stuck && failed);
  ASSERT_EQ(stuck->x.size(), 1u);  // the stuck run marked
  EXPECT_DOUBLE_EQ(stuck->x[0], 5.0);
  ASSERT_EQ(failed->x.size(), 2u);  // both failures, in order of the value: 10 and 20 mm
  EXPECT_DOUBLE_EQ(failed->x[0], 10.0);
  EXPECT_DOUBLE_EQ(failed->x[1], 20.0);

  test::TempDir dir("plot_closed_loop");
  EXPECT_TRUE(writePlotPng(e, (dir / "e.png").string()).ok());
  EXPECT_TRUE(writePlotPng(paths, (dir / "p.png").string()).ok());
  EXPECT_TRUE(writePlotPng(sw, (dir / "s.png").string()).ok());
  auto im = readImageRgb((dir / "p.png").string());
  ASSERT_TRUE(im.ok());
  EXPECT_EQ(im->width, paths.width);
  EXPECT_EQ(im->height, paths.height);
}
