// DICOM pixel data: each file decoded with GDCM in a child process (child_process.hpp), rescaled to int16
// HU and sent to the parent, which writes it straight into the volume's voxels.
#include <gdcmImage.h>
#include <gdcmImageHelper.h>
#include <gdcmImageReader.h>
#include <gdcmPhotometricInterpretation.h>
#include <gdcmPixelFormat.h>

#include <new>
#include <sstream>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "dicom_detail.hpp"

namespace needlesteer::io::detail {

namespace {

std::string decodeInChild(const std::string& file, int rows, int cols, int frames, std::vector<Voxel>& out,
                          SliceRecord& record, const std::ostringstream& log) {
  gdcm::ImageReader reader;
  reader.SetFileName(file.c_str());
  if (!reader.Read()) {
    const auto messages = gdcmMessages(log.str());
    return "GDCM cannot read an image from it" + (messages.empty() ? std::string() : ": " + messages.back());
  }
  const gdcm::Image& image = reader.GetImage();
  const unsigned int* dims = image.GetDimensions();
  const int nframes = image.GetNumberOfDimensions() == 3 ? static_cast<int>(dims[2]) : 1;
  if (static_cast<int>(dims[0]) != cols || static_cast<int>(dims[1]) != rows || nframes != frames) {
    return "its image is " + std::to_string(dims[0]) + "×" + std::to_string(dims[1]) + "×" +
           std::to_string(nframes) + ", its header says " + std::to_string(cols) + "×" +
           std::to_string(rows) + "×" + std::to_string(frames);
  }
  const gdcm::PixelFormat& pf = image.GetPixelFormat();
  if (pf.GetSamplesPerPixel() != 1 ||
      image.GetPhotometricInterpretation() == gdcm::PhotometricInterpretation::PALETTE_COLOR) {
    return "it is a colour image (" +
           std::string(gdcm::PhotometricInterpretation::GetPIString(image.GetPhotometricInterpretation())) +
           "); only greyscale images can be imported";
  }
  const std::size_t count = static_cast<std::size_t>(rows) * cols * frames;
  const unsigned long length = image.GetBufferLength();
  std::vector<char> raw(length);
  if (!image.GetBuffer(raw.data())) {
    return "GDCM cannot decode its pixel data (transfer syntax " +
           std::string(gdcm::TransferSyntax::GetTSString(image.GetTransferSyntax())) + ")";
  }
  if (log.str().find("Incomplete Pixel Data") != std::string::npos) {
    return "it is truncated: its pixel data ends before the " + std::to_string(length) +
           " bytes its header announces";
  }
  record.slope = image.GetSlope();
  record.intercept = image.GetIntercept();
  const double* origin = image.GetOrigin();
  const double* spacing = image.GetSpacing();
  const double* cosines = image.GetDirectionCosines();
  for (int i = 0; i < 3; ++i) {
    record.origin[i] = origin[i];
    record.spacing[i] = spacing[i];
  }
  for (int i = 0; i < 6; ++i) record.cosines[i] = cosines[i];
  out.resize(count);
  const std::size_t bytesPerSample = count ? length / count : 0;
  const char* in = raw.data();
  using ST = gdcm::PixelFormat::ScalarType;
  const ST type = pf.GetScalarType();
  const auto need = [&](std::size_t size) { return bytesPerSample == size && length >= count * size; };
  const double s = record.slope;
  const double b = record.intercept;
  if ((type == ST::INT8) && need(1)) {
    convertToHu<std::int8_t>(in, count, s, b, out.data(), record.stats);
  } else if (type == ST::UINT8 && need(1)) {
    convertToHu<std::uint8_t>(in, count, s, b, out.data(), record.stats);
  } else if ((type == ST::INT16 || type == ST::INT12) && need(2)) {
    convertToHu<std::int16_t>(in, count, s, b, out.data(), record.stats);
  } else if ((type == ST::UINT16 || type == ST::UINT12) && need(2)) {
    convertToHu<std::uint16_t>(in, count, s, b, out.data(), record.stats);
  } else if (type == ST::INT32 && need(4)) {
    convertToHu<std::int32_t>(in, count, s, b, out.data(), record.stats);
  } else if (type == ST::UINT32 && need(4)) {
    convertToHu<std::uint32_t>(in, count, s, b, out.data(), record.stats);
  } else if (type == ST::FLOAT32 && need(4)) {
    convertToHu<float>(in, count, s, b, out.data(), record.stats);
  } else if (type == ST::FLOAT64 && need(8)) {
    convertToHu<double>(in, count, s, b, out.data(), record.stats);
  } else {
    return "its pixel format (BitsAllocated " + std::to_string(pf.GetBitsAllocated()) + ", BitsStored " +
           std::to_string(pf.GetBitsStored()) + ", PixelRepresentation " +
           std::to_string(pf.GetPixelRepresentation()) + ", " + std::to_string(length) + " bytes for " +
           std::to_string(count) + " values) is not supported";
  }
  return {};
}

void readInChild(ChildChannel& channel, const std::vector<std::string>& files, int rows, int cols,
                 int frames) {
  std::ostringstream log;
  silenceGdcmInto(log);
  // As ITK does: apply Rescale Slope/Intercept whatever the modality (GDCM otherwise ignores it for MR).
  gdcm::ImageHelper::SetForceRescaleInterceptSlope(true);
  std::vector<Voxel> out;
  for (std::size_t i = 0; i < files.size(); ++i) {
    SliceRecord record;
    log.str("");
    record.error = decodeInChild(files[i], rows, cols, frames, out, record, log);
    record.gdcmLog = log.str();
    channel.u32(static_cast<std::uint32_t>(i));
    channel.str(record.error);
    channel.str(record.gdcmLog);
    if (record.error.empty()) {
      for (double v : record.origin) channel.f64(v);
      for (double v : record.spacing) channel.f64(v);
      for (double v : record.cosines) channel.f64(v);
      channel.f64(record.slope);
      channel.f64(record.intercept);
      channel.i64(record.stats.rounded);
      channel.f64(record.stats.largestRounding);
      channel.i64(record.stats.clamped);
      channel.bytes(out.data(), out.size() * sizeof(Voxel));
    }
    channel.flush();
    if (!record.error.empty()) return;
  }
}

}  // namespace

Result<std::vector<SliceRecord>> readSlices(const std::vector<std::string>& files, int rows, int cols,
                                            int frames, Volume& volume, Progress progress,
                                            const std::string& what) {
  std::vector<SliceRecord> records(files.size());
  const std::size_t perFile = static_cast<std::size_t>(rows) * cols * frames;
  std::size_t received = 0;
  std::string failure;
  std::size_t failedIndex = 0;
  bool allocated = false;
  const ChildExit exit = runInChildProcess(
      [&](ChildChannel& channel) { readInChild(channel, files, rows, cols, frames); },
      [&](ParentChannel& channel) {
        // Allocated after the fork: pages shared with the child would be copied when written.
        try {
          volume.voxels.resize(perFile * files.size());
          allocated = true;
        } catch (const std::bad_alloc&) {
          return false;
        }
        channel.setStillWanted([&] { return !progress.cancelledFlag(); });
        for (;;) {
          std::uint32_t index = 0;
          if (!channel.u32(index) || index >= files.size()) return true;
          SliceRecord& r = records[index];
          if (!channel.str(r.error) || !channel.str(r.gdcmLog)) return true;
          if (!r.error.empty()) {
            failure = r.error;
            failedIndex = index;
            return true;
          }
          bool ok = true;
          for (double& v : r.origin) ok = ok && channel.f64(v);
          for (double& v : r.spacing) ok = ok && channel.f64(v);
          for (double& v : r.cosines) ok = ok && channel.f64(v);
          ok = ok && channel.f64(r.slope) && channel.f64(r.intercept) && channel.i64(r.stats.rounded) &&
               channel.f64(r.stats.largestRounding) && channel.i64(r.stats.clamped) &&
               channel.bytes(volume.voxels.data() + perFile * index, perFile * sizeof(Voxel));
          if (!ok) return true;
          received = index + 1;
          if (!progress.report(static_cast<double>(received) / static_cast<double>(files.size())))
            return false;
        }
      });
  if (exit.started && !allocated) {
    return engine::makeError("cannot import " + inQuotes(what) + ": not enough memory for " +
                             std::to_string(perFile * files.size()) + " voxels");
  }
  if (exit.stoppedByParent || progress.cancelledFlag()) return cancelledError(what);
  if (!exit.started) return engine::makeError("cannot read " + inQuotes(what) + ": " + exit.error);
  if (!failure.empty())
    return engine::makeError("cannot import " + inQuotes(files[failedIndex]) + ": " + failure);
  if (received < files.size()) {
    return engine::makeError("cannot import " + inQuotes(files[received]) + ": " +
                             describeChildFailure(exit) + " while decoding it (a malformed DICOM file)");
  }
  return records;
}

}  // namespace needlesteer::io::detail
