#include "needlesteer/io/camera/camera_frame.hpp"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "camera_cv.hpp"

namespace needlesteer::io {

std::vector<std::uint8_t> encodeJpeg(const CameraFrame& frame, int quality) {
  std::vector<std::uint8_t> out;
  if (frame.empty()) return out;
  cv::imencode(".jpg", detail::asMat(frame), out, {cv::IMWRITE_JPEG_QUALITY, quality});
  return out;
}

engine::Result<CameraFrame> decodeImage(const std::vector<std::uint8_t>& bytes) {
  if (bytes.empty()) return engine::makeError("cannot decode an image from no bytes");
  cv::Mat m = cv::imdecode(bytes, cv::IMREAD_COLOR);
  if (m.empty())
    return engine::makeError("cannot decode an image from " + std::to_string(bytes.size()) + " bytes");
  return detail::fromMat(m);
}

engine::Result<CameraFrame> readImageFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    return engine::makeError("cannot read image '" + path + "': no such file");
  cv::Mat m = cv::imread(path, cv::IMREAD_COLOR);
  if (m.empty()) return engine::makeError("cannot read image '" + path + "': not an image OpenCV can decode");
  return detail::fromMat(m);
}

engine::Status writeImageFile(const CameraFrame& frame, const std::string& path) {
  if (frame.empty()) return engine::makeError("cannot write image '" + path + "': the frame is empty");
  bool written = false;
  try {
    written = cv::imwrite(path, detail::asMat(frame));
  } catch (const cv::Exception& e) {
    return engine::makeError("cannot write image '" + path + "': " + e.what());
  }
  if (!written) return engine::makeError("cannot write image '" + path + "'");
  return {};
}

}  // namespace needlesteer::io
