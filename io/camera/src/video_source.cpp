#include "needlesteer/io/camera/video_source.hpp"

#include <cmath>
#include <filesystem>
#include <opencv2/videoio.hpp>

#include "camera_cv.hpp"

namespace needlesteer::io {

struct VideoSource::Capture {
  cv::VideoCapture capture;
};

struct VideoFileWriter::Writer {
  cv::VideoWriter writer;
};

VideoSource::VideoSource(std::unique_ptr<Capture> capture, std::string name, bool isFile)
    : capture_(std::move(capture)),
      name_(std::move(name)),
      isFile_(isFile),
      opened_(std::chrono::steady_clock::now()) {
  cv::VideoCapture& c = capture_->capture;
  width_ = static_cast<int>(c.get(cv::CAP_PROP_FRAME_WIDTH));
  height_ = static_cast<int>(c.get(cv::CAP_PROP_FRAME_HEIGHT));
  const double fps = c.get(cv::CAP_PROP_FPS);
  fps_ = std::isfinite(fps) && fps > 0 ? fps : 0.0;
  if (isFile_) {
    const double n = c.get(cv::CAP_PROP_FRAME_COUNT);
    frameCount_ = std::isfinite(n) && n >= 0 ? static_cast<int>(std::lround(n)) : -1;
  }
}
VideoSource::~VideoSource() = default;
VideoSource::VideoSource(VideoSource&&) noexcept = default;
VideoSource& VideoSource::operator=(VideoSource&&) noexcept = default;

engine::Result<VideoSource> VideoSource::openFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    return engine::makeError("cannot open video '" + path + "': no such file");
  auto capture = std::make_unique<Capture>();
  try {
    // FFmpeg first (it reads the common containers), then whatever else OpenCV was built with.
    capture->capture.open(path, cv::CAP_FFMPEG);
    if (!capture->capture.isOpened()) capture->capture.open(path, cv::CAP_ANY);
  } catch (const cv::Exception& e) {
    return engine::makeError("cannot open video '" + path + "': " + e.what());
  }
  if (!capture->capture.isOpened()) {
    return engine::makeError("cannot open video '" + path + "': not a video file OpenCV can read");
  }
  VideoSource source(std::move(capture), path, true);
  if (source.width_ <= 0 || source.height_ <= 0) {
    return engine::makeError("cannot open video '" + path + "': it gives no frame size");
  }
  return source;
}

engine::Result<VideoSource> VideoSource::openCamera(int index) {
  const std::string name = "camera " + std::to_string(index);
  if (index < 0) return engine::makeError("cannot open " + name + ": the index must be ≥ 0");
  auto capture = std::make_unique<Capture>();
  try {
    capture->capture.open(index, cv::CAP_ANY);
  } catch (const cv::Exception& e) {
    return engine::makeError("cannot open " + name + ": " + e.what());
  }
  if (!capture->capture.isOpened())
    return engine::makeError("cannot open " + name + ": no such camera, or it is busy");
  return VideoSource(std::move(capture), name, false);
}

std::string VideoSource::backend() const {
  try {
    return capture_->capture.getBackendName();
  } catch (const cv::Exception&) {
    return "unknown";
  }
}

engine::Result<std::optional<CameraFrame>> VideoSource::next() {
  cv::Mat m;
  bool ok = false;
  try {
    ok = capture_->capture.read(m);
  } catch (const cv::Exception& e) {
    return engine::makeError("cannot read " + (isFile_ ? "video '" + name_ + "'" : name_) + ": " + e.what());
  }
  if (!ok || m.empty()) {
    if (isFile_) return std::optional<CameraFrame>{};
    return engine::makeError("cannot read " + name_ + ": it stopped delivering frames");
  }
  CameraFrame f = detail::fromMat(m);
  f.index = nextIndex_++;
  if (isFile_ && fps_ > 0) {
    f.time = f.index / fps_;
  } else {
    f.time = std::chrono::duration<double>(std::chrono::steady_clock::now() - opened_).count();
  }
  return std::optional<CameraFrame>(std::move(f));
}

engine::Status VideoSource::seek(int frame) {
  if (!isFile_) return engine::makeError("cannot seek " + name_ + ": a camera is live");
  if (frame < 0 || (frameCount_ >= 0 && frame >= frameCount_)) {
    return engine::makeError("cannot seek video '" + name_ + "' to frame " + std::to_string(frame) +
                             ": it has " + std::to_string(frameCount_) + " frames");
  }
  if (!capture_->capture.set(cv::CAP_PROP_POS_FRAMES, frame)) {
    return engine::makeError("cannot seek video '" + name_ + "' to frame " + std::to_string(frame));
  }
  nextIndex_ = frame;
  return {};
}

VideoFileWriter::VideoFileWriter(std::unique_ptr<Writer> writer, std::string path, int width, int height)
    : writer_(std::move(writer)), path_(std::move(path)), width_(width), height_(height) {}
VideoFileWriter::~VideoFileWriter() { close(); }
VideoFileWriter::VideoFileWriter(VideoFileWriter&&) noexcept = default;
VideoFileWriter& VideoFileWriter::operator=(VideoFileWriter&&) noexcept = default;

engine::Result<VideoFileWriter> VideoFileWriter::create(const std::string& path, int width, int height,
                                                        double fps) {
  if (width <= 0 || height <= 0)
    return engine::makeError("cannot write video '" + path + "': the frame size must be positive");
  if (!(std::isfinite(fps) && fps > 0))
    return engine::makeError("cannot write video '" + path + "': the frame rate must be > 0");
  auto w = std::make_unique<Writer>();
  try {
    w->writer.open(path, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps,
                   cv::Size(width, height));
  } catch (const cv::Exception& e) {
    return engine::makeError("cannot write video '" + path + "': " + e.what());
  }
  if (!w->writer.isOpened()) return engine::makeError("cannot write video '" + path + "'");
  return VideoFileWriter(std::move(w), path, width, height);
}

engine::Result<int> VideoFileWriter::write(const CameraFrame& frame) {
  if (!writer_ || !writer_->writer.isOpened()) return engine::makeError("video '" + path_ + "' is closed");
  if (frame.width != width_ || frame.height != height_) {
    return engine::makeError("video '" + path_ + "' is " + std::to_string(width_) + " × " +
                             std::to_string(height_) + " px, the frame " + std::to_string(frame.width) +
                             " × " + std::to_string(frame.height));
  }
  writer_->writer.write(detail::asMat(frame));
  return frames_++;
}

void VideoFileWriter::close() {
  if (writer_) writer_->writer.release();
}

}  // namespace needlesteer::io
