// Hand–eye calibration (Umeyama, rigid) against a known transform: exact recovery without noise,
// and with Gaussian noise of σ per coordinate a residual RMS at the value least squares predicts,
// σ·sqrt(3 − 6/N) for the 3-D residual of N markers (6 fitted parameters out of 3N coordinates).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "needlesteer/io/camera/hand_eye_calibration.hpp"

namespace needlesteer::io {
namespace {

using engine::Vec3;

Eigen::Isometry3d knownTransform() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(2.1, Vec3(0.3, -0.8, 0.5).normalized()).toRotationMatrix();
  t.translation() = Vec3(0.142, -0.051, 0.318);
  return t;
}

std::vector<Vec3> cloud(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.05, 0.05);  // markers within a 100 mm box
  std::vector<Vec3> p;
  for (int i = 0; i < n; ++i) p.emplace_back(u(rng), u(rng), u(rng));
  return p;
}

TEST(HandEyeCalibration, NoiseFreeMarkersGiveTheTransformExactly) {
  const auto robot = cloud(6, 1);
  std::vector<Vec3> image;
  for (const Vec3& p : robot) image.push_back(knownTransform() * p);
  const auto r = calibrateHandEye(robot, image);
  ASSERT_TRUE(r) << r.error();
  EXPECT_LT((r->robotToImage.linear() - knownTransform().linear()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((r->robotToImage.translation() - knownTransform().translation()).norm(), 1e-9);
  ASSERT_EQ(r->residuals.size(), 6u);
  for (double e : r->residuals) EXPECT_LT(e, 1e-9);
  EXPECT_NEAR(r->robotToImage.linear().determinant(), 1.0, 1e-12);  // a rotation, not a reflection
}

TEST(HandEyeCalibration, WithNoiseTheResidualRmsIsTheNoiseLevel) {
  const int n = 1000;
  const double sigma = 0.2e-3;  // 0.2 mm per coordinate
  const auto robot = cloud(n, 2);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<Vec3> image;
  for (const Vec3& p : robot) image.push_back(knownTransform() * p + Vec3(noise(rng), noise(rng), noise(rng)));
  const auto r = calibrateHandEye(robot, image);
  ASSERT_TRUE(r) << r.error();
  const double expected = sigma * std::sqrt(3.0 - 6.0 / n);
  EXPECT_NEAR(r->rms, expected, 0.05 * expected) << "rms " << r->rms * 1e3 << " mm";
  // The fit is far better than one marker: the translation error shrinks like σ/sqrt(N).
  EXPECT_LT((r->robotToImage.translation() - knownTransform().translation()).norm(), 5 * sigma / std::sqrt(n));
  std::printf("1000 markers, sigma 0.2 mm: residual rms %.4f mm (expected %.4f mm)\n", r->rms * 1e3, expected * 1e3);
}

TEST(HandEyeCalibration, AnOutlierMarkerHasTheLargestResidual) {
  const auto robot = cloud(8, 4);
  std::vector<Vec3> image;
  for (const Vec3& p : robot) image.push_back(knownTransform() * p);
  image[5] += Vec3(0.005, 0, 0);  // one marker 5 mm off
  const auto r = calibrateHandEye(robot, image);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->worst, 5);
  EXPECT_GT(r->residuals[5], 0.003);
}

TEST(HandEyeCalibration, TooFewCollinearOrMismatchedMarkersFailLoudly) {
  const std::vector<Vec3> two{{0, 0, 0}, {0.01, 0, 0}};
  auto r = calibrateHandEye(two, two);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), "hand-eye calibration: needs at least 3 markers, got 2");
  const std::vector<Vec3> line{{0, 0, 0}, {0.01, 0, 0}, {0.02, 0, 0}, {0.03, 0, 0}};
  r = calibrateHandEye(line, line);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("collinear"), std::string::npos);
  r = calibrateHandEye(line, two);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("4 robot points but 2 image points"), std::string::npos);
  std::vector<Vec3> bad = cloud(4, 5);
  bad[2].x() = std::nan("");
  EXPECT_FALSE(calibrateHandEye(bad, cloud(4, 5)));
}

}  // namespace
}  // namespace needlesteer::io
