#pragma once
// The figures of the closed-loop report (`needlesteer-cli insert --out`) and of the sensitivity sweep
// (`needlesteer-cli sweep --out`), rendered by figure_png.hpp. Inputs in SI units; the plots show mm.
#include <optional>
#include <string>
#include <vector>

#include "needlesteer/engine/closed_loop.hpp"
#include "needlesteer/ui/plots/figure.hpp"

namespace needlesteer::ui::plots {

// Tip error in the plant against depth, over the commands with the needle inserted, with the run's mean
// and the paper's reported mean (0.75 mm, §VI-A) as horizontal references.
Figure errorDepthFigure(const engine::ClosedLoopReport& report);

// What the two views of the 3D paths show (metres). Empty vectors are left out of the plot.
struct PathsPlotData {
  std::vector<engine::Vec3> restTrajectory;      // the desired trajectory, rest configuration
  std::vector<engine::Vec3> deformedTrajectory;  // the same curve deformed with the plant at the end
  std::vector<engine::Vec3> tipPath;             // the plant's needle tip, command by command
  std::vector<engine::Vec3> finalShaft;          // the plant's needle nodes at the end
  std::optional<engine::Obstacle> obstacle;      // a vertical cylinder (z axis)
  std::optional<std::array<engine::Vec3, 2>> foamBox;  // min, max corners
};
PathsPlotData pathsPlotData(const engine::ClosedLoopReport& report, const engine::Scenario& scenario);

// Two panels, as the paper's two cameras: a top view (x–y) above a front view (x–z).
Figure pathsFigure(const PathsPlotData& data);

struct SweepPoint {
  double value = 0.0;  // the parameter's value as given (SI)
  double meanError = 0.0, maxError = 0.0;  // m
  std::string status;  // reached, stuck, failed, progressing, plant_failed
};
// Mean and max tip error per value of the controller parameter `param` (a scenario key); stuck runs
// are circled in black, failed and plant_failed ones in purple. Lengths (d_n, markers.noise) are shown in mm.
Figure sweepFigure(const std::string& param, const std::vector<SweepPoint>& points);

}  // namespace needlesteer::ui::plots
