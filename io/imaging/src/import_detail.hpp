#pragma once
// Shared by the importers (DICOM through GDCM, the other formats through ITK): progress and cancellation,
// conversion of stored values to int16 HU with a count of what it changed, and the DICOM entry points.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>

#include "needlesteer/io/imaging/image_import.hpp"

namespace needlesteer::io::detail {

// Maps the progress of one phase into [from, to] of the caller's callback; cancellation is sticky.
class Progress {
 public:
  Progress(const ProgressCallback& callback, const std::atomic<bool>* cancel)
      : callback_(&callback), cancel_(cancel) {}
  Progress phase(double from, double to) const {
    Progress p = *this;
    p.from_ = from_ + (to_ - from_) * from;
    p.to_ = from_ + (to_ - from_) * to;
    return p;
  }
  // False when the caller cancelled (through the flag or the callback).
  bool report(double fraction) {
    if (cancelledFlag()) return false;
    if (*callback_) {
      const double f = std::clamp(from_ + (to_ - from_) * fraction, 0.0, 1.0);
      if (f >= last_) {
        last_ = f;
        if (!(*callback_)(f)) {
          stopped_ = true;
          return false;
        }
      }
    }
    return !stopped_;
  }
  // Only the flag (cheap, any thread); report() also asks the callback.
  bool cancelledFlag() const { return stopped_ || (cancel_ && cancel_->load()); }

 private:
  const ProgressCallback* callback_;
  const std::atomic<bool>* cancel_;
  double from_ = 0.0;
  double to_ = 1.0;
  double last_ = 0.0;
  bool stopped_ = false;
};

inline engine::Error cancelledError(const std::string& path) {
  return engine::makeError("cancelled: the import of '" + path + "' was cancelled");
}

// What converting stored values to int16 HU changed.
struct ConversionStats {
  std::int64_t rounded = 0;  // values that were not integers
  double largestRounding = 0.0;
  std::int64_t clamped = 0;  // values outside −32768..32767 (or not finite)
  void add(const ConversionStats& o) {
    rounded += o.rounded;
    largestRounding = std::max(largestRounding, o.largestRounding);
    clamped += o.clamped;
  }
};

// out[i] = round(in[i] · slope + intercept), clamped to int16. `in` may be unaligned (a raw buffer).
template <typename T>
void convertToHu(const char* in, std::size_t count, double slope, double intercept, Voxel* out,
                 ConversionStats& stats) {
  constexpr double lo = std::numeric_limits<Voxel>::min();
  constexpr double hi = std::numeric_limits<Voxel>::max();
  if constexpr (std::is_integral_v<T>) {
    if (slope == 1.0 && intercept == std::floor(intercept) && std::abs(intercept) < 1e9) {
      const auto shift = static_cast<std::int64_t>(intercept);
      for (std::size_t i = 0; i < count; ++i) {
        T v;
        std::memcpy(&v, in + i * sizeof(T), sizeof(T));
        std::int64_t hu = static_cast<std::int64_t>(v) + shift;
        if (hu < -32768 || hu > 32767) {
          ++stats.clamped;
          hu = std::clamp<std::int64_t>(hu, -32768, 32767);
        }
        out[i] = static_cast<Voxel>(hu);
      }
      return;
    }
  }
  for (std::size_t i = 0; i < count; ++i) {
    T v;
    std::memcpy(&v, in + i * sizeof(T), sizeof(T));
    const double hu = static_cast<double>(v) * slope + intercept;
    if (!std::isfinite(hu)) {
      ++stats.clamped;
      out[i] = 0;
      continue;
    }
    double r = std::nearbyint(hu);
    const double change = std::abs(hu - r);
    if (change > 1e-6) {
      ++stats.rounded;
      stats.largestRounding = std::max(stats.largestRounding, change);
    }
    if (r < lo || r > hi) {
      ++stats.clamped;
      r = std::clamp(r, lo, hi);
    }
    out[i] = static_cast<Voxel>(r);
  }
}

// The warnings a person must see about a conversion, appended to `warnings`; an error when more than 1%
// of the values had to be clamped (not a CT in HU: an RT dose grid, a float map...): that volume would be
// wrong, not approximate.
Status describeConversion(const ConversionStats& stats, std::size_t voxelCount, const std::string& path,
                          std::vector<std::string>& warnings);

// An error unless `voxelCount` int16 voxels fit in the memory available now (MemAvailable): better a
// message than the kernel's out-of-memory killer.
Status checkMemory(std::size_t voxelCount, const std::string& path);

// DICOM (dicom_*.cpp).
bool looksLikeDicom(const std::string& path);
Result<ImportResult> importDicomFolder(const std::string& folder, const ImportOptions& options);
Result<ImportResult> importDicomFile(const std::string& file, const ImportOptions& options);

}  // namespace needlesteer::io::detail
