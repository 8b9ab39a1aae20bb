#pragma once
// One video frame as plain data: 8-bit BGR pixels, row by row, with no padding (OpenCV's CV_8UC3
// layout, so the io layer wraps it without a copy), and when it was taken.
#include <cstdint>
#include <string>
#include <vector>

#include "needlesteer/engine/result.hpp"

namespace needlesteer::io {

struct CameraFrame {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> bgr;  // width × height × 3 bytes
  double time = 0;                // [s] on the clock of the source (file position or monotonic clock)
  int index = 0;                  // frame number in the source, from 0

  CameraFrame() = default;
  CameraFrame(int w, int h) : width(w), height(h), bgr(static_cast<std::size_t>(w) * h * 3, 0) {}
  bool empty() const { return width <= 0 || height <= 0; }
  std::uint8_t* pixel(int x, int y) { return bgr.data() + (static_cast<std::size_t>(y) * width + x) * 3; }
  const std::uint8_t* pixel(int x, int y) const {
    return bgr.data() + (static_cast<std::size_t>(y) * width + x) * 3;
  }
};

// JPEG in memory (quality 0–100), as recordings store frames; decoding fails with a message on bytes
// that are not a JPEG (or any image OpenCV reads).
std::vector<std::uint8_t> encodeJpeg(const CameraFrame& frame, int quality = 90);
engine::Result<CameraFrame> decodeImage(const std::vector<std::uint8_t>& bytes);
// Image files (PNG, JPEG ... by extension); errors name the file.
engine::Result<CameraFrame> readImageFile(const std::string& path);
engine::Status writeImageFile(const CameraFrame& frame, const std::string& path);

}  // namespace needlesteer::io
