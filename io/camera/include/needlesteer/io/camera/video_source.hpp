#pragma once
// Video frames from a camera (by index) or a video file, through cv::VideoCapture, each with a
// timestamp: for a file, frame index / frame rate (its position in the file); for a camera, seconds on
// the monotonic clock since the source opened. The AR view runs from a file when no camera is connected.
#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "needlesteer/engine/result.hpp"
#include "needlesteer/io/camera/camera_frame.hpp"

namespace needlesteer::io {

class VideoSource {
 public:
  // Errors name the file (missing, not a video OpenCV can read) or the camera index.
  static engine::Result<VideoSource> openFile(const std::string& path);
  static engine::Result<VideoSource> openCamera(int index);
  ~VideoSource();
  VideoSource(VideoSource&&) noexcept;
  VideoSource& operator=(VideoSource&&) noexcept;

  // The next frame, std::nullopt at the end of a file; an error when a camera stops delivering.
  engine::Result<std::optional<CameraFrame>> next();
  // Files only: the frame that next() returns after it.
  engine::Status seek(int frame);

  bool isFile() const { return isFile_; }
  const std::string& name() const { return name_; }  // the path, or "camera N"
  int width() const { return width_; }
  int height() const { return height_; }
  double fps() const { return fps_; }             // 0 when the source does not say
  int frameCount() const { return frameCount_; }  // files: as the container says; cameras: -1
  std::string backend() const;

 private:
  struct Capture;
  VideoSource(std::unique_ptr<Capture> capture, std::string name, bool isFile);
  std::unique_ptr<Capture> capture_;
  std::string name_;
  bool isFile_ = false;
  int width_ = 0, height_ = 0, frameCount_ = -1, nextIndex_ = 0;
  double fps_ = 0;
  std::chrono::steady_clock::time_point opened_;
};

// Writes one camera's frames to a Motion-JPEG AVI file (what a recording refers to by path and frame
// index when it does not hold the frames itself).
class VideoFileWriter {
 public:
  static engine::Result<VideoFileWriter> create(const std::string& path, int width, int height, double fps);
  ~VideoFileWriter();
  VideoFileWriter(VideoFileWriter&&) noexcept;
  VideoFileWriter& operator=(VideoFileWriter&&) noexcept;
  // Returns the frame's index in the file.
  engine::Result<int> write(const CameraFrame& frame);
  void close();

 private:
  struct Writer;
  explicit VideoFileWriter(std::unique_ptr<Writer> writer, std::string path, int width, int height);
  std::unique_ptr<Writer> writer_;
  std::string path_;
  int width_ = 0, height_ = 0, frames_ = 0;
};

}  // namespace needlesteer::io
