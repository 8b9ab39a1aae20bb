#include "needlesteer/ui/plots/closed_loop_figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

namespace needlesteer::ui::plots {

namespace {

constexpr double kMm = 1e3;
constexpr double kPaperMeanErrorMm = 0.75;  // §VI-A, equal parameters
const Rgb kBlue{31, 119, 180}, kOrange{255, 127, 14}, kGreen{44, 160, 44}, kRed{214, 39, 40},
    kPurple{148, 103, 189}, kGray{127, 127, 127}, kBlack{0, 0, 0};

std::string mm(double metres) {
  char s[32];
  std::snprintf(s, sizeof s, "%.3f", metres * kMm);
  return s;
}

// A polyline's projection on the axes (a, b) in mm.
PlotSeries projection(const std::vector<engine::Vec3>& points, int a, int b, std::string label, Rgb color,
                      SeriesStyle style, int thickness = 2) {
  PlotSeries s{std::move(label), {}, {}, color, style, thickness};
  for (const auto& p : points) {
    s.x.push_back(p[a] * kMm);
    s.y.push_back(p[b] * kMm);
  }
  return s;
}

void addViewSeries(PlotPanel& panel, const PathsPlotData& d, int b) {
  if (d.foamBox) {
    const auto& lo = (*d.foamBox)[0];
    const auto& hi = (*d.foamBox)[1];
    panel.series.push_back({"foam", {lo[0] * kMm, hi[0] * kMm, hi[0] * kMm, lo[0] * kMm, lo[0] * kMm},
                            {lo[b] * kMm, lo[b] * kMm, hi[b] * kMm, hi[b] * kMm, lo[b] * kMm}, kGray,
                            SeriesStyle::line, 1});
  }
  if (d.obstacle) {
    const auto& o = *d.obstacle;
    PlotSeries s{"obstacle", {}, {}, kRed, SeriesStyle::line, 2};
    if (b == 1) {  // top view: the cylinder's circle
      for (int i = 0; i <= 72; ++i) {
        const double t = 2.0 * std::numbers::pi * i / 72.0;
        s.x.push_back((o.center[0] + o.radius * std::cos(t)) * kMm);
        s.y.push_back((o.center[1] + o.radius * std::sin(t)) * kMm);
      }
    } else {  // front view: its silhouette through the foam's thickness
      const double z0 = d.foamBox ? (*d.foamBox)[0][2] : o.center[2] - o.radius;
      const double z1 = d.foamBox ? (*d.foamBox)[1][2] : o.center[2] + o.radius;
      const double x0 = o.center[0] - o.radius, x1 = o.center[0] + o.radius;
      s.x = {x0 * kMm, x1 * kMm, x1 * kMm, x0 * kMm, x0 * kMm};
      s.y = {z0 * kMm, z0 * kMm, z1 * kMm, z1 * kMm, z0 * kMm};
    }
    panel.series.push_back(std::move(s));
  }
  if (!d.restTrajectory.empty())
    panel.series.push_back(projection(d.restTrajectory, 0, b, "desired (rest)", kGreen, SeriesStyle::dashed));
  if (!d.deformedTrajectory.empty())
    panel.series.push_back(projection(d.deformedTrajectory, 0, b, "desired (deformed)", kOrange, SeriesStyle::line));
  if (!d.finalShaft.empty())
    panel.series.push_back(projection(d.finalShaft, 0, b, "needle shaft (end)", kPurple, SeriesStyle::linePoints));
  if (!d.tipPath.empty())
    panel.series.push_back(projection(d.tipPath, 0, b, "plant tip path", kBlue, SeriesStyle::line));
}

std::string sweepAxisLabel(const std::string& param, double& scale) {
  scale = 1.0;
  if (param == "d_n" || param == "markers.noise") {
    scale = kMm;
    return param + " [mm]";
  }
  if (param == "tissue.E" || param == "needle.E") return param + " [Pa]";
  if (param == "controller.max_speed") {
    scale = kMm;
    return param + " [mm/s]";
  }
  return param + " [-]";
}

}  // namespace

Figure errorDepthFigure(const engine::ClosedLoopReport& r) {
  Figure f;
  f.width = 960;
  f.height = 540;
  PlotPanel p;
  p.title = "Tip error against depth (plant, " + std::string(engine::toString(r.space)) + "-space Jacobian)";
  p.xLabel = "depth [mm]";
  p.yLabel = "tip error [mm]";
  PlotSeries err{"tip error", {}, {}, kBlue, SeriesStyle::line, 2};
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& q : r.samples) {
    if (!q.inserted) continue;
    err.x.push_back(q.depth * kMm);
    err.y.push_back(q.tipError * kMm);
    lo = std::min(lo, q.depth * kMm);
    hi = std::max(hi, q.depth * kMm);
  }
  p.series.push_back(std::move(err));
  if (p.series.front().x.empty()) {
    f.panels.push_back(std::move(p));
    return f;
  }
  p.series.push_back({"mean " + mm(r.meanError) + " mm", {lo, hi}, {r.meanError * kMm, r.meanError * kMm}, kOrange,
                      SeriesStyle::dashed, 2});
  p.series.push_back({"paper mean 0.75 mm", {lo, hi}, {kPaperMeanErrorMm, kPaperMeanErrorMm}, kGray,
                      SeriesStyle::dashed, 1});
  // Errors are distances: the axis starts at 0.
  double ymax = kPaperMeanErrorMm;
  for (double y : p.series.front().y)
    if (std::isfinite(y)) ymax = std::max(ymax, y);
  p.yRange = std::array<double, 2>{0.0, ymax};
  f.panels.push_back(std::move(p));
  return f;
}

PathsPlotData pathsPlotData(const engine::ClosedLoopReport& r, const engine::Scenario& s) {
  PathsPlotData d;
  d.restTrajectory = s.trajectory;
  for (const auto& q : r.samples) d.tipPath.push_back(q.plantTip);
  d.deformedTrajectory = r.plantTrajectory;
  d.finalShaft = r.plantShaft;
  if (s.hasObstacle) d.obstacle = s.obstacle;
  const engine::SceneDescription scene = engine::sceneDescription(s.plant);
  if (!scene.mesh.nodes.empty()) {
    engine::Vec3 lo = scene.mesh.nodes.front(), hi = lo;
    for (const auto& x : scene.mesh.nodes) {
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
    d.foamBox = std::array<engine::Vec3, 2>{lo, hi};
  }
  return d;
}

Figure pathsFigure(const PathsPlotData& d) {
  Figure f;
  f.width = 960;
  f.height = 900;
  PlotPanel top, front;
  top.title = "Top view (x-y)";
  top.xLabel = "x [mm]";
  top.yLabel = "y [mm]";
  front.title = "Front view (x-z)";
  front.xLabel = "x [mm]";
  front.yLabel = "z [mm]";
  top.xPad = top.yPad = front.xPad = front.yPad = 0.02;  // the foam's outline clear of the frame
  addViewSeries(top, d, 1);
  addViewSeries(front, d, 2);
  f.panels = {std::move(top), std::move(front)};
  return f;
}

Figure sweepFigure(const std::string& param, const std::vector<SweepPoint>& points) {
  Figure f;
  f.width = 960;
  f.height = 540;
  double scale = 1.0;
  PlotPanel p;
  p.xLabel = sweepAxisLabel(param, scale);
  p.yLabel = "tip error [mm]";
  p.title = "Sensitivity to the controller's " + param + " (plant tip error)";
  p.xPad = 0.04;  // the rings around the first and last values inside the plot area
  PlotSeries mean{"mean error", {}, {}, kBlue, SeriesStyle::linePoints, 2};
  PlotSeries max{"max error", {}, {}, kRed, SeriesStyle::linePoints, 2};
  PlotSeries stuck{"stuck", {}, {}, kBlack, SeriesStyle::rings, 2};
  // A run that failed (the controller's simulation, or the plant's) is marked apart from a local minimum.
  PlotSeries failed{"failed", {}, {}, kPurple, SeriesStyle::rings, 2};
  std::vector<SweepPoint> sorted = points;
  std::stable_sort(sorted.begin(), sorted.end(), [](const SweepPoint& a, const SweepPoint& b) { return a.value < b.value; });
  double ymax = 0.0;
  for (const auto& q : sorted) {
    if (!std::isfinite(q.value) || !std::isfinite(q.meanError) || !std::isfinite(q.maxError)) continue;
    mean.x.push_back(q.value * scale);
    mean.y.push_back(q.meanError * kMm);
    max.x.push_back(q.value * scale);
    max.y.push_back(q.maxError * kMm);
    ymax = std::max(ymax, q.maxError * kMm);
    if (q.status == "stuck") {
      stuck.x.push_back(q.value * scale);
      stuck.y.push_back(q.meanError * kMm);
    } else if (q.status == "failed" || q.status == "plant_failed") {
      failed.x.push_back(q.value * scale);
      failed.y.push_back(q.meanError * kMm);
    }
  }
  if (!mean.x.empty()) p.yRange = std::array<double, 2>{0.0, std::max(ymax, 1e-3)};
  p.series.push_back(std::move(mean));
  p.series.push_back(std::move(max));
  if (!stuck.x.empty()) p.series.push_back(std::move(stuck));
  if (!failed.x.empty()) p.series.push_back(std::move(failed));
  f.panels.push_back(std::move(p));
  return f;
}

}  // namespace needlesteer::ui::plots
