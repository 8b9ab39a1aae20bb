// Camera: intrinsic calibration from OpenCV's own chessboard photographs (Debian's opencv-doc) against
// the calibration OpenCV's sample wrote for them; projection against the pinhole and radial-distortion
// formulas; camera pose recovered from synthetic projections of a known pose; AR drawing on the pixel
// the pinhole model gives; video files read back with the frame count and size their AVI header says.
#include <glob.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>

#include "needlesteer/io/camera/ar_overlay.hpp"
#include "needlesteer/io/camera/camera_calibration.hpp"
#include "needlesteer/io/camera/camera_pose.hpp"
#include "needlesteer/io/camera/video_source.hpp"
#include "temp_dir.hpp"

namespace needlesteer::io {
namespace {

using engine::Vec3;

// Debian's opencv-doc (scripts/packages.txt) ships OpenCV's sample data.
const std::string kOpenCvData = "/usr/share/doc/opencv-doc/examples/data";

std::vector<std::string> globFiles(const std::string& pattern) {
  std::vector<std::string> out;
  glob_t g{};
  if (glob(pattern.c_str(), 0, nullptr, &g) == 0) {
    for (std::size_t i = 0; i < g.gl_pathc; ++i) out.emplace_back(g.gl_pathv[i]);
  }
  globfree(&g);
  return out;
}

CameraIntrinsics testCamera() {
  CameraIntrinsics c;
  c.width = 640;
  c.height = 480;
  c.fx = 800;
  c.fy = 790;
  c.cx = 321.5;
  c.cy = 238.25;
  return c;
}

CameraPose testPose() {
  CameraPose p;
  p.rotation = Eigen::AngleAxisd(0.3, Vec3(0.2, 1.0, -0.4).normalized()).toRotationMatrix();
  p.translation = {-0.02, 0.01, 0.35};
  return p;
}

Vec2 pinhole(const CameraIntrinsics& c, const CameraPose& p, const Vec3& x) {
  const Vec3 q = p.rotation * x + p.translation;
  return {c.fx * q.x() / q.z() + c.cx, c.fy * q.y() / q.z() + c.cy};
}

// The foam block of the paper (100 × 60 × 10 mm) as corner and edge points, in front of the camera.
std::vector<Vec3> worldPoints() {
  std::vector<Vec3> out;
  for (double x : {0.0, 0.05, 0.1}) {
    for (double y : {0.0, 0.03, 0.06}) {
      for (double z : {0.0, 0.01}) out.emplace_back(x - 0.05, y - 0.03, z);
    }
  }
  return out;
}

TEST(CameraCalibration, OpenCvSampleImagesGiveTheSamplesCalibration) {
  const auto images = globFiles(kOpenCvData + "/left[0-9][0-9].jpg");
  const std::string reference = kOpenCvData + "/left_intrinsics.yml";
  if (images.size() != 13 || !std::filesystem::exists(reference)) {
    GTEST_SKIP() << "OpenCV's chessboard images are not installed (Debian package opencv-doc: " << kOpenCvData
                 << ")";
  }
  // left_intrinsics.yml: written by OpenCV's cpp/calibration.cpp sample for these 13 images of a 9x6
  // board, 25 mm squares, flags 2 (CALIB_FIX_ASPECT_RATIO, aspect ratio 1).
  auto expected = loadIntrinsics(reference);
  ASSERT_TRUE(expected) << expected.error();
  ASSERT_TRUE(expected->rms);
  ChessboardOptions options;
  options.columns = 9;
  options.rows = 6;
  options.squareSize = 0.025;
  options.fixAspectRatio = true;
  auto result = calibrateFromChessboards(images, options);
  ASSERT_TRUE(result) << result.error();
  EXPECT_EQ(result->used.size(), 13u);
  EXPECT_TRUE(result->rejected.empty());
  const CameraIntrinsics& c = result->camera;
  EXPECT_EQ(c.width, expected->width);
  EXPECT_EQ(c.height, expected->height);
  EXPECT_NEAR(c.fx, expected->fx, 0.02 * expected->fx);
  EXPECT_NEAR(c.fy, expected->fy, 0.02 * expected->fy);
  EXPECT_DOUBLE_EQ(c.fx, c.fy);
  EXPECT_NEAR(c.cx, expected->cx, 0.02 * expected->cx);
  EXPECT_NEAR(c.cy, expected->cy, 0.02 * expected->cy);
  ASSERT_TRUE(c.rms);
  EXPECT_NEAR(*c.rms, *expected->rms, 0.1 * *expected->rms);
  ASSERT_EQ(c.distortion.size(), 5u);
  EXPECT_NEAR(c.distortion[0], expected->distortion[0], 0.05 * std::abs(expected->distortion[0]));  // k1
  ASSERT_EQ(result->viewErrors.size(), 13u);
  std::cout << "calibrated fx = fy " << c.fx << ", cx " << c.cx << ", cy " << c.cy << ", k1 "
            << c.distortion[0] << ", RMS " << *c.rms << " px; OpenCV's sample: " << expected->fx << ", "
            << expected->cx << ", " << expected->cy << ", " << expected->distortion[0] << ", "
            << *expected->rms << "\n";
  // Free aspect ratio: the same camera within a few per cent.
  options.fixAspectRatio = false;
  auto free = calibrateFromChessboards(images, options);
  ASSERT_TRUE(free) << free.error();
  EXPECT_NEAR(free->camera.fx, expected->fx, 0.03 * expected->fx);
  EXPECT_NEAR(free->camera.fy, expected->fy, 0.03 * expected->fy);
  EXPECT_LE(*free->camera.rms, *c.rms + 1e-9);  // one more free parameter cannot fit worse
  std::cout << "free aspect: fx " << free->camera.fx << ", fy " << free->camera.fy << ", cx "
            << free->camera.cx << ", cy " << free->camera.cy << ", RMS " << *free->camera.rms << " px\n";
}

TEST(CameraCalibration, WrongBoardAndMissingImagesAreErrors) {
  const auto images = globFiles(kOpenCvData + "/left0[1-3].jpg");
  if (images.size() != 3) GTEST_SKIP() << "OpenCV's chessboard images are not installed (opencv-doc)";
  ChessboardOptions wrong;
  wrong.columns = 12;
  wrong.rows = 11;
  auto r = calibrateFromChessboards(images, wrong);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("found it in 0 of 3"), std::string::npos) << r.error();
  auto missing = calibrateFromChessboards({kOpenCvData + "/left01.jpg", "/nonexistent/left99.jpg"}, {});
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().find("/nonexistent/left99.jpg"), std::string::npos) << missing.error();
}

TEST(CameraIntrinsicsFile, SavesAndLoadsOpenCvYaml) {
  test::TempDir dir("camera_yaml");
  CameraIntrinsics c = testCamera();
  c.distortion = {-0.25, 0.08, 1e-3, -2e-4, 0.01};
  c.rms = 0.31;
  const std::string path = (dir / "top.yml").string();
  ASSERT_TRUE(saveIntrinsics(c, path));
  auto back = loadIntrinsics(path);
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(back->width, 640);
  EXPECT_EQ(back->fx, c.fx);
  EXPECT_EQ(back->cy, c.cy);
  EXPECT_EQ(back->distortion, c.distortion);
  EXPECT_EQ(back->rms, c.rms);
  std::ifstream text(path);
  const std::string first((std::istreambuf_iterator<char>(text)), {});
  EXPECT_EQ(first.rfind("%YAML:1.0", 0), 0u);

  auto missing = loadIntrinsics((dir / "none.yml").string());
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().find("none.yml': no such file"), std::string::npos) << missing.error();
  const std::string garbage = (dir / "garbage.yml").string();
  { std::ofstream(garbage) << "%YAML:1.0\nimage_width: 640\nimage_height: 480\ncamera_matrix: 5\n"; }
  auto bad = loadIntrinsics(garbage);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().find("garbage.yml"), std::string::npos) << bad.error();
  EXPECT_NE(bad.error().find("camera_matrix"), std::string::npos) << bad.error();
}

TEST(CameraProjection, MatchesThePinholeAndRadialDistortionFormulas) {
  CameraIntrinsics c = testCamera();
  const CameraPose pose = testPose();
  const auto world = worldPoints();
  const auto px = projectPoints(c, pose, world);
  for (std::size_t i = 0; i < world.size(); ++i) {
    ASSERT_TRUE(px[i]);
    EXPECT_NEAR((*px[i] - pinhole(c, pose, world[i])).norm(), 0.0, 1e-9);
  }
  // Radial distortion k1, k2: x_d = x (1 + k1 r² + k2 r⁴) on the normalised coordinates.
  c.distortion = {-0.3, 0.1, 0, 0};
  const auto distorted = projectPoints(c, pose, world);
  for (std::size_t i = 0; i < world.size(); ++i) {
    const Vec3 q = pose.toCamera(world[i]);
    const double x = q.x() / q.z(), y = q.y() / q.z(), r2 = x * x + y * y;
    const double f = 1 - 0.3 * r2 + 0.1 * r2 * r2;
    ASSERT_TRUE(distorted[i]);
    EXPECT_NEAR(distorted[i]->x(), c.fx * x * f + c.cx, 1e-9);
    EXPECT_NEAR(distorted[i]->y(), c.fy * y * f + c.cy, 1e-9);
  }
  // Behind the camera: no pixel.
  const auto behind =
      projectPoints(c, pose, {pose.rotation.transpose() * (Vec3(0, 0, -0.1) - pose.translation)});
  EXPECT_FALSE(behind[0]);
}

TEST(CameraPoseEstimation, RecoversAKnownPoseExactlyAndDegradesGentlyWithNoise) {
  const CameraIntrinsics c = testCamera();
  const CameraPose truth = testPose();
  const auto world = worldPoints();
  std::vector<Vec2> pixels;
  for (const auto& x : world) pixels.push_back(pinhole(c, truth, x));
  auto exact = estimateCameraPose(c, world, pixels);
  ASSERT_TRUE(exact) << exact.error();
  EXPECT_LT((exact->pose.rotation - truth.rotation).norm(), 1e-9);
  EXPECT_LT((exact->pose.translation - truth.translation).norm(), 1e-10);
  EXPECT_LT(exact->rmsError, 1e-8);

  // Gaussian pixel noise σ = 0.5 px per coordinate on 18 points: the RMS of the 2D residuals is about
  // σ √2 √(1 − 6 / 36) ≈ 0.65 px (6 pose parameters fitted to 36 coordinates).
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.5);
  std::vector<Vec2> noisy = pixels;
  double noiseSq = 0;
  for (auto& p : noisy) {
    const Vec2 n(noise(rng), noise(rng));
    p += n;
    noiseSq += n.squaredNorm();
  }
  const double truthRms = std::sqrt(noiseSq / static_cast<double>(noisy.size()));
  auto est = estimateCameraPose(c, world, noisy);
  ASSERT_TRUE(est) << est.error();
  std::cout << "σ = 0.5 px: residual RMS " << est->rmsError << " px, rotation error "
            << Eigen::AngleAxisd(est->pose.rotation * truth.rotation.transpose()).angle() * 180 / M_PI
            << "°, translation error " << (est->pose.translation - truth.translation).norm() * 1e3 << " mm\n";
  EXPECT_LE(est->rmsError, truthRms + 1e-9);  // the least-squares pose fits at least as well as the true one
  std::cout << "(the true pose's RMS: " << truthRms << " px)\n";
  EXPECT_GT(est->rmsError, 0.45);
  EXPECT_LT(est->rmsError, 0.85);
  EXPECT_EQ(est->residuals.size(), world.size());
  const double angle = Eigen::AngleAxisd(est->pose.rotation * truth.rotation.transpose()).angle();
  EXPECT_LT(angle, 0.5 * M_PI / 180);
  EXPECT_LT((est->pose.translation - truth.translation).norm(), 2e-3);

  auto few = estimateCameraPose(c, {world.begin(), world.begin() + 3}, {pixels.begin(), pixels.begin() + 3});
  ASSERT_FALSE(few);
  EXPECT_NE(few.error().find("at least 4"), std::string::npos);
  std::vector<Vec3> line;
  for (int i = 0; i < 6; ++i) line.emplace_back(0.01 * i, 0, 0);
  std::vector<Vec2> linePixels;
  for (const auto& x : line) linePixels.push_back(pinhole(c, truth, x));
  auto collinear = estimateCameraPose(c, line, linePixels);
  ASSERT_FALSE(collinear);
  EXPECT_NE(collinear.error().find("one line"), std::string::npos);
}

TEST(ArOverlay, APointLandsOnThePixelThePinholeModelGives) {
  ArView view{testCamera(), testPose()};
  const Vec3 x(0.01, -0.005, 0.004);
  const Vec2 expected = pinhole(view.camera, view.pose, x);
  CameraFrame frame(640, 480);
  OverlayStyle style;
  style.pointRadius = 1;
  ASSERT_EQ(drawValuePoints(frame, view, {x}, {1.0}, 0.0, 1.0, style), 1);
  const int u = static_cast<int>(std::lround(expected.x())), v = static_cast<int>(std::lround(expected.y()));
  const Bgr red = valueColour(1.0, 0.0, 1.0);
  EXPECT_EQ(red, (Bgr{0, 0, 255}));
  EXPECT_EQ(frame.pixel(u, v)[2], 255);
  EXPECT_EQ(frame.pixel(u, v)[0], 0);
  // Nothing else beyond the disc's radius.
  int lit = 0;
  for (int y = 0; y < frame.height; ++y) {
    for (int xx = 0; xx < frame.width; ++xx) {
      if (frame.pixel(xx, y)[2] != 0) {
        ++lit;
        EXPECT_LE(std::hypot(xx - expected.x(), y - expected.y()), 2.0) << xx << ", " << y;
      }
    }
  }
  EXPECT_GE(lit, 1);
  EXPECT_EQ(valueColour(0.0, 0.0, 1.0), (Bgr{255, 0, 0}));
  EXPECT_EQ(valueColour(0.5, 0.0, 1.0), (Bgr{0, 255, 0}));

  // A straight 3D segment projects to a straight segment (no distortion): its midpoint is drawn.
  CameraFrame lines(640, 480);
  const Vec3 a(-0.04, -0.02, 0.0), b(0.04, 0.02, 0.0);
  EXPECT_EQ(drawTrajectory(lines, view, {a, b}), 2);
  const Vec2 mid = 0.5 * (pinhole(view.camera, view.pose, a) + pinhole(view.camera, view.pose, b));
  const auto* m = lines.pixel(static_cast<int>(std::lround(mid.x())), static_cast<int>(std::lround(mid.y())));
  EXPECT_GT(m[1] + m[2], 200);
  // The needle's part behind the camera is left out, the rest drawn.
  CameraFrame needle(640, 480);
  const Vec3 behind = view.pose.rotation.transpose() * (Vec3(0, 0, -0.05) - view.pose.translation);
  EXPECT_EQ(drawNeedle(needle, view, {a, b, behind}), 2);
  EXPECT_EQ(drawOutline(needle, view, {a, b, Vec3(0.04, -0.02, 0)}), 3);
}

// The AVI main header (RIFF "avih" chunk, Microsoft's AVI file format): frame period, count and size,
// read here directly from the file's bytes, independent of OpenCV.
struct AviHeader {
  std::uint32_t microSecPerFrame = 0, totalFrames = 0, width = 0, height = 0;
};
std::optional<AviHeader> readAviHeader(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::string head(4096, '\0');
  f.read(head.data(), static_cast<std::streamsize>(head.size()));
  if (head.compare(0, 4, "RIFF") != 0 || head.compare(8, 4, "AVI ") != 0) return std::nullopt;
  const std::size_t at = head.find("avih");
  if (at == std::string::npos || at + 48 > head.size()) return std::nullopt;
  auto u32 = [&](std::size_t o) {
    std::uint32_t v = 0;
    for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(head[at + 8 + o + i]);
    return v;
  };
  return AviHeader{u32(0), u32(16), u32(32), u32(36)};
}

TEST(VideoSource, ReadsOpenCvsSampleVideoAsItsHeaderSays) {
  const std::string path = kOpenCvData + "/Megamind.avi";
  const auto header = readAviHeader(path);
  if (!header) GTEST_SKIP() << "OpenCV's sample video is not installed (opencv-doc: " << path << ")";
  auto source = VideoSource::openFile(path);
  ASSERT_TRUE(source) << source.error();
  EXPECT_TRUE(source->isFile());
  EXPECT_EQ(source->width(), static_cast<int>(header->width));
  EXPECT_EQ(source->height(), static_cast<int>(header->height));
  EXPECT_NEAR(source->fps(), 1e6 / header->microSecPerFrame, 0.01);
  int frames = 0;
  double lastTime = -1;
  for (;;) {
    auto f = source->next();
    ASSERT_TRUE(f) << f.error();
    if (!*f) break;
    EXPECT_EQ((*f)->index, frames);
    EXPECT_EQ((*f)->width, static_cast<int>(header->width));
    EXPECT_GT((*f)->time, lastTime);
    lastTime = (*f)->time;
    ++frames;
  }
  EXPECT_EQ(frames, static_cast<int>(header->totalFrames));
  EXPECT_NEAR(lastTime, (frames - 1) * header->microSecPerFrame * 1e-6, 1e-3);
}

TEST(VideoSource, WrittenMjpegFileReadsBack) {
  test::TempDir dir("video_mjpg");
  const std::string path = (dir / "top.avi").string();
  constexpr int kFrames = 12, kW = 160, kH = 120;
  {
    auto writer = VideoFileWriter::create(path, kW, kH, 30.0);
    ASSERT_TRUE(writer) << writer.error();
    for (int i = 0; i < kFrames; ++i) {
      CameraFrame f(kW, kH);
      // A white 20 × 20 square that moves 10 px right per frame.
      for (int y = 50; y < 70; ++y) {
        for (int x = 10 * i; x < 10 * i + 20; ++x) std::fill_n(f.pixel(x, y), 3, 255);
      }
      auto index = writer->write(f);
      ASSERT_TRUE(index) << index.error();
      EXPECT_EQ(*index, i);
    }
    EXPECT_FALSE(writer->write(CameraFrame(kW + 1, kH)));
  }
  const auto header = readAviHeader(path);
  ASSERT_TRUE(header);
  EXPECT_EQ(header->totalFrames, static_cast<std::uint32_t>(kFrames));
  EXPECT_EQ(header->width, static_cast<std::uint32_t>(kW));
  auto source = VideoSource::openFile(path);
  ASSERT_TRUE(source) << source.error();
  EXPECT_EQ(source->frameCount(), kFrames);
  EXPECT_NEAR(source->fps(), 30.0, 1e-6);
  for (int i = 0; i < kFrames; ++i) {
    auto f = source->next();
    ASSERT_TRUE(f && *f) << i;
    EXPECT_NEAR((*f)->time, i / 30.0, 1e-9);
    EXPECT_GT((*f)->pixel(10 * i + 10, 60)[1], 200) << "frame " << i;        // inside the square
    EXPECT_LT((*f)->pixel((10 * i + 80) % kW, 20)[1], 50) << "frame " << i;  // background
  }
  auto end = source->next();
  ASSERT_TRUE(end);
  EXPECT_FALSE(*end);
  ASSERT_TRUE(source->seek(5));
  auto five = source->next();
  ASSERT_TRUE(five && *five);
  EXPECT_EQ((*five)->index, 5);
  EXPECT_GT((*five)->pixel(60, 60)[1], 200);
  EXPECT_FALSE(source->seek(kFrames));
}

TEST(VideoSource, MissingAndCorruptFilesAreErrorsNamingThem) {
  test::TempDir dir("video_bad");
  auto missing = VideoSource::openFile((dir / "none.avi").string());
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().find("none.avi': no such file"), std::string::npos) << missing.error();
  const std::string junk = (dir / "junk.avi").string();
  { std::ofstream(junk) << std::string(20000, 'j'); }
  auto corrupt = VideoSource::openFile(junk);
  ASSERT_FALSE(corrupt);
  EXPECT_NE(corrupt.error().find("junk.avi'"), std::string::npos) << corrupt.error();
  EXPECT_NE(corrupt.error().find("not a video"), std::string::npos) << corrupt.error();
  auto camera = VideoSource::openCamera(-1);
  ASSERT_FALSE(camera);
  EXPECT_NE(camera.error().find("camera -1"), std::string::npos);
}

}  // namespace
}  // namespace needlesteer::io
