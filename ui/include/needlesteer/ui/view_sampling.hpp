#pragma once
// Reslicing shared by the 2D views: a plane through a volume, sampled on a grid, window/level applied and
// the label overlay blended in, into a QImage. All coordinates are LPS millimetres (io::Volume's frame).
#include <Eigen/Core>
#include <QColor>
#include <QImage>
#include <cstdint>
#include <vector>

#include "needlesteer/io/imaging/segmentation.hpp"
#include "needlesteer/io/imaging/volume.hpp"

namespace needlesteer::ui {

// A rectangle of samples in a plane: sample (c, r) lies at origin + c·spacingU·u + r·spacingV·v.
// u points to the screen's right, v down; w is the normal (u × v or its opposite: the direction slices
// advance in, e.g. +x for sagittal slices although sagittal screens show +y right and +z up).
struct SlicePlane {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // mm, LPS, the centre of sample (0, 0)
  Eigen::Vector3d u = Eigen::Vector3d::UnitX();
  Eigen::Vector3d v = Eigen::Vector3d::UnitY();
  Eigen::Vector3d w = Eigen::Vector3d::UnitZ();
  double spacingU = 1.0;  // mm between sample centres
  double spacingV = 1.0;
  int width = 0;  // samples
  int height = 0;

  const Eigen::Vector3d& normal() const { return w; }
  Eigen::Vector3d samplePoint(double c, double r) const { return origin + c * spacingU * u + r * spacingV * v; }
  // Continuous sample coordinates (c, r) of a point projected on the plane, and its signed distance (mm).
  Eigen::Vector2d sampleCoordinates(const Eigen::Vector3d& p) const;
  double distance(const Eigen::Vector3d& p) const { return (p - origin).dot(normal()); }
  // Field of view in mm: the samples' cells, edge to edge.
  double widthMm() const { return width * spacingU; }
  double heightMm() const { return height * spacingV; }
};

// The slices of a volume perpendicular to one world axis: slice i is first shifted by i·step along normal.
// For an axis-aligned volume the samples are the voxel centres (one sample per voxel).
struct SliceStack {
  SlicePlane first;
  double step = 1.0;  // mm between slices
  int count = 0;

  SlicePlane plane(int index) const;
  // The nearest slice to a point (clamped to the stack).
  int nearestIndex(const Eigen::Vector3d& p) const;
};

// The stack of `volume` whose screen axes are u (right) and v (down) and whose slices advance along w (all
// unit vectors, normally ± world axes).
SliceStack makeSliceStack(const io::Volume& volume, const Eigen::Vector3d& u, const Eigen::Vector3d& v,
                          const Eigen::Vector3d& w);

// Colours the views share, so that a plan looks the same in 2D and 3D.
inline const QColor kTrajectoryColour{255, 60, 255};  // magenta
inline const QColor kControlPointColour{255, 230, 0};  // yellow
inline const QColor kCrosshairColour{0, 255, 255};     // cyan
inline const QColor kSupportColour{255, 110, 0};       // orange: the model's fixed nodes

enum class Interpolation { Nearest, Linear };

// HU at an LPS point; nullopt-free: `outside` outside the volume.
double sampleVolume(const io::Volume& volume, const Eigen::Vector3d& lpsMm, Interpolation interpolation,
                    double outside = io::kAirHu);
// The label of the voxel nearest to an LPS point; kLabelAir outside.
std::uint8_t sampleLabel(const io::LabelImage& labels, const Eigen::Vector3d& lpsMm);

// The linear window/level map: 255 · clamp((v − (level − window/2)) / window, 0, 1), rounded.
int windowLevelGrey(double value, double window, double level);

// Overlay colours: foam amber, thread red, markers green, obstacles blue; air (and unknown) transparent.
QColor labelColour(std::uint8_t label);

struct ResliceOptions {
  double window = 600.0;  // HU, as SliceView::kDefaultWindow
  double level = -700.0;
  double labelOpacity = 0.4;
  Interpolation interpolation = Interpolation::Nearest;
};

// The plane sampled into a width × height RGB32 image (row r = sample row r).
QImage reslice(const io::Volume& volume, const io::LabelImage* labels, const SlicePlane& plane,
               const ResliceOptions& options);

}  // namespace needlesteer::ui
