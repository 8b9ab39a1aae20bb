#pragma once
// Set-up shared by the GUI tests: the demo phantom (built once per test executable), its ground truth as
// Eigen vectors, and counting pixels in a rendered frame.
#include <Eigen/Core>
#include <QColor>
#include <QDir>
#include <QImage>
#include <QString>
#include <array>
#include <set>

#include "needlesteer/io/imaging/phantom.hpp"

namespace needlesteer::ui::test {

// The demo phantom at supersampling 2: faster, and voxel faces lie on the foam's faces either way.
inline const io::Phantom& phantom() {
  static const io::Phantom p = [] {
    io::PhantomOptions options;
    options.supersampling = 2;
    return io::makePhantom(options);
  }();
  return p;
}

inline Eigen::Vector3d vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

// Pixels of `img` for which `pred(QColor)` holds.
template <class Pred>
int countPixels(const QImage& img, Pred pred) {
  int n = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x)
      if (pred(img.pixelColor(x, y))) ++n;
  return n;
}

// Distinct colours on every other pixel of every other row: a flat frame has few, a rendered scene many.
inline int distinctColours(const QImage& img) {
  std::set<QRgb> colours;
  for (int y = 0; y < img.height(); y += 2)
    for (int x = 0; x < img.width(); x += 2) colours.insert(img.pixel(x, y));
  return int(colours.size());
}

// Keeps a frame in the test output folder, for a person to look at.
inline void saveFrame(const QImage& image, const QString& name) {
  QDir().mkpath(QStringLiteral(NEEDLESTEER_TEST_OUTPUT_DIR));
  image.save(QStringLiteral(NEEDLESTEER_TEST_OUTPUT_DIR "/") + name);
}

}  // namespace needlesteer::ui::test
