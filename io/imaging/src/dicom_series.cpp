// DICOM: folder scan, series selection, slice ordering and gap detection, pixel reading to HU.
// GDCM runs in a child process (child_process.hpp): the parent never parses DICOM itself, so a GDCM abort on
// a malformed file becomes an error message naming that file.
#include <gdcmImage.h>
#include <gdcmImageHelper.h>
#include <gdcmImageReader.h>
#include <gdcmPhotometricInterpretation.h>
#include <gdcmPixelFormat.h>
#include <gdcmReader.h>
#include <gdcmStringFilter.h>
#include <gdcmTrace.h>
#include <gdcmUIDs.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <vector>

#include "child_process.hpp"
#include "import_detail.hpp"

namespace fs = std::filesystem;

namespace needlesteer::io::detail {

namespace {

// The header fields the scan reads (everything before the pixel data that import needs).
enum TagId : int {
  kSeriesUid,
  kStudyUid,
  kPatientName,
  kPatientId,
  kStudyDescription,
  kStudyDate,
  kSeriesDescription,
  kSeriesNumber,
  kModality,
  kManufacturer,
  kSopClass,
  kPosition,
  kOrientation,
  kInstanceNumber,
  kRows,
  kColumns,
  kFrames,
  kPixelSpacing,
  kSliceThickness,
  kSamplesPerPixel,
  kTagCount
};

const std::array<gdcm::Tag, kTagCount> kTags = {
    gdcm::Tag(0x0020, 0x000e), gdcm::Tag(0x0020, 0x000d), gdcm::Tag(0x0010, 0x0010),
    gdcm::Tag(0x0010, 0x0020), gdcm::Tag(0x0008, 0x1030), gdcm::Tag(0x0008, 0x0020),
    gdcm::Tag(0x0008, 0x103e), gdcm::Tag(0x0020, 0x0011), gdcm::Tag(0x0008, 0x0060),
    gdcm::Tag(0x0008, 0x0070), gdcm::Tag(0x0008, 0x0016), gdcm::Tag(0x0020, 0x0032),
    gdcm::Tag(0x0020, 0x0037), gdcm::Tag(0x0020, 0x0013), gdcm::Tag(0x0028, 0x0010),
    gdcm::Tag(0x0028, 0x0011), gdcm::Tag(0x0028, 0x0008), gdcm::Tag(0x0028, 0x0030),
    gdcm::Tag(0x0018, 0x0050), gdcm::Tag(0x0028, 0x0002)};

struct FileHeader {
  enum class State { Parsed, NotParsed, Crashed };
  std::string file;
  State state = State::NotParsed;
  std::string problem;  // why it could not be parsed
  std::array<std::string, kTagCount> tags;
  std::string mediaStorage;  // (0002,0002) from the file meta header
  std::string gdcmLog;

  const std::string& operator[](TagId id) const { return tags[id]; }
  bool isImage() const { return state == State::Parsed && !tags[kRows].empty() && !tags[kColumns].empty(); }
};

std::string inQuotes(const std::string& path) { return "'" + path + "'"; }

std::string trim(std::string s) {
  const auto isPad = [](char c) { return c == ' ' || c == '\0' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && isPad(s.back())) s.pop_back();
  std::size_t b = 0;
  while (b < s.size() && isPad(s[b])) ++b;
  return s.substr(b);
}

// A DICOM multi-valued decimal string "a\b\c" → numbers; empty when a value is not a number or the count
// differs from `expected`.
std::vector<double> parseDecimals(const std::string& text, std::size_t expected) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, '\\')) {
    item = trim(item);
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(v)) return {};
    values.push_back(v);
  }
  if (values.size() != expected) return {};
  return values;
}

int parseInt(const std::string& text, int fallback) {
  const std::string t = trim(text);
  if (t.empty()) return fallback;
  char* end = nullptr;
  const long v = std::strtol(t.c_str(), &end, 10);
  if (end != t.c_str() + t.size()) return fallback;
  return static_cast<int>(v);
}

std::string sopClassName(const std::string& uid) {
  if (uid.empty()) return "unknown SOP class";
  gdcm::UIDs u;
  if (u.SetFromUID(uid.c_str()) && u.GetName()) return std::string(u.GetName());
  return uid;
}

// GDCM's log is "Warning: In <source>, line N, function F\n<message>\n\n"; keep the messages.
std::vector<std::string> gdcmMessages(const std::string& log) {
  std::vector<std::string> messages;
  std::stringstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    line = trim(line);
    if (line.empty() || line.rfind("Warning: In ", 0) == 0 || line.rfind("Error: In ", 0) == 0 ||
        line.rfind("Debug: In ", 0) == 0) {
      continue;
    }
    messages.push_back(line);
  }
  return messages;
}

void silenceGdcmInto(std::ostringstream& log) {
  gdcm::Trace::SetStream(log);
  gdcm::Trace::SetWarningStream(log);
  gdcm::Trace::SetErrorStream(log);
  gdcm::Trace::SetDebugStream(log);
  gdcm::Trace::DebugOff();
}

// ---------------------------------------------------------------------------------------------------
// Header scan: in the child, read the selected tags of files[start...] and send one record per file.

void scanInChild(ChildChannel& channel, const std::vector<std::string>& files, std::size_t start) {
  std::ostringstream log;
  silenceGdcmInto(log);
  const std::set<gdcm::Tag> wanted(kTags.begin(), kTags.end());
  for (std::size_t i = start; i < files.size(); ++i) {
    gdcm::Reader reader;
    reader.SetFileName(files[i].c_str());
    const bool ok = reader.ReadSelectedTags(wanted);
    channel.u32(static_cast<std::uint32_t>(i));
    channel.u32(ok ? 1 : 0);
    if (ok) {
      gdcm::StringFilter filter;
      filter.SetFile(reader.GetFile());
      const gdcm::DataSet& ds = reader.GetFile().GetDataSet();
      for (const gdcm::Tag& tag : kTags) {
        channel.str(ds.FindDataElement(tag) && !ds.GetDataElement(tag).IsEmpty() ? trim(filter.ToString(tag))
                                                                                 : std::string());
      }
      channel.str(trim(reader.GetFile().GetHeader().GetMediaStorageAsString()));
    }
    channel.str(log.str());
    log.str("");
    channel.flush();
  }
}

// Reads the headers of `files` (in child processes; one that dies on a file is restarted after it).
Result<std::vector<FileHeader>> scanHeaders(const std::vector<std::string>& files, Progress progress,
                                            const std::string& what) {
  std::vector<FileHeader> headers(files.size());
  for (std::size_t i = 0; i < files.size(); ++i) headers[i].file = files[i];
  std::size_t next = 0;
  while (next < files.size()) {
    std::size_t received = next;
    const ChildExit exit = runInChildProcess(
        [&](ChildChannel& channel) { scanInChild(channel, files, next); },
        [&](ParentChannel& channel) {
          channel.setStillWanted([&] { return !progress.cancelledFlag(); });
          for (;;) {
            std::uint32_t index = 0;
            std::uint32_t ok = 0;
            if (!channel.u32(index) || !channel.u32(ok) || index >= files.size()) return true;
            FileHeader h;
            h.file = files[index];
            h.state = ok ? FileHeader::State::Parsed : FileHeader::State::NotParsed;
            if (ok) {
              for (auto& value : h.tags) {
                if (!channel.str(value)) return true;
              }
              if (!channel.str(h.mediaStorage)) return true;
            }
            if (!channel.str(h.gdcmLog)) return true;
            if (!ok) {
              const auto messages = gdcmMessages(h.gdcmLog);
              h.problem =
                  messages.empty() ? "GDCM cannot parse it" : "GDCM cannot parse it: " + messages.back();
            }
            headers[index] = std::move(h);
            received = index + 1;
            if (!progress.report(static_cast<double>(received) / static_cast<double>(files.size())))
              return false;
          }
        });
    if (exit.stoppedByParent || progress.cancelledFlag()) return cancelledError(what);
    if (!exit.started)
      return engine::makeError("cannot read the DICOM headers of " + inQuotes(what) + ": " + exit.error);
    if (received < files.size()) {
      headers[received].state = FileHeader::State::Crashed;
      headers[received].problem = describeChildFailure(exit) + " while parsing it (a malformed DICOM file)";
      next = received + 1;
    } else {
      next = files.size();
    }
  }
  return headers;
}

// ---------------------------------------------------------------------------------------------------
// Slice geometry and order.

using Vec3 = std::array<double, 3>;

Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
Vec3 scaled(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
Vec3 minus(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }

// Row, column and slice directions as ITK's GDCMImageIO makes them: normal = row × column, then the row
// re-orthogonalised. False when the cosines are degenerate.
bool orthonormalFrame(const std::vector<double>& cosines, Vec3& row, Vec3& col, Vec3& normal) {
  if (cosines.size() != 6) return false;
  row = {cosines[0], cosines[1], cosines[2]};
  col = {cosines[3], cosines[4], cosines[5]};
  normal = cross(row, col);
  const double n = norm(normal);
  if (!(n > 1e-6)) return false;
  normal = scaled(normal, 1.0 / n);
  row = cross(col, normal);
  const double r = norm(row);
  if (!(r > 1e-6)) return false;
  row = scaled(row, 1.0 / r);
  col = cross(normal, row);
  return true;
}

struct Ordering {
  std::vector<std::size_t> order;  // indices into the series' headers, in slice order
  std::vector<double> positions;   // along the normal, in slice order; empty when unknown
  bool byPosition = false;
};

// Orders by ImagePositionPatient · normal when every file has a position and they share an orientation,
// otherwise by InstanceNumber, then file name.
Ordering orderSlices(const std::vector<const FileHeader*>& files) {
  Ordering o;
  o.order.resize(files.size());
  std::iota(o.order.begin(), o.order.end(), 0);
  Vec3 row, col, normal;
  bool havePositions = orthonormalFrame(parseDecimals((*files[0])[kOrientation], 6), row, col, normal);
  std::vector<double> s(files.size(), 0.0);
  for (std::size_t i = 0; havePositions && i < files.size(); ++i) {
    const auto p = parseDecimals((*files[i])[kPosition], 3);
    if (p.empty()) {
      havePositions = false;
      break;
    }
    s[i] = dot({p[0], p[1], p[2]}, normal);
  }
  if (havePositions) {
    std::stable_sort(o.order.begin(), o.order.end(),
                     [&](std::size_t a, std::size_t b) { return s[a] < s[b]; });
    for (std::size_t i : o.order) o.positions.push_back(s[i]);
    o.byPosition = true;
  } else {
    std::stable_sort(o.order.begin(), o.order.end(), [&](std::size_t a, std::size_t b) {
      const int ia = parseInt((*files[a])[kInstanceNumber], 0);
      const int ib = parseInt((*files[b])[kInstanceNumber], 0);
      if (ia != ib) return ia < ib;
      return files[a]->file < files[b]->file;
    });
  }
  return o;
}

std::string fileName(const std::string& path) { return fs::path(path).filename().string(); }

std::string mm(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", std::abs(v) < 5e-7 ? 0.0 : v);
  return buf;
}

// ---------------------------------------------------------------------------------------------------
// Pixel reading: in the child, decode each file with GDCM, rescale to HU and send the int16 slice.

struct SliceRecord {
  std::string error;
  std::string gdcmLog;
  Vec3 origin{};
  Vec3 spacing{};
  std::array<double, 6> cosines{};
  double slope = 1.0;
  double intercept = 0.0;
  ConversionStats stats;
};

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

// Reads `files` (already in slice order) into `volume.voxels` (allocated, rows·cols·frames per file).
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

// ---------------------------------------------------------------------------------------------------

void fillMetadata(const FileHeader& h, VolumeMetadata& m, std::string& modality) {
  m.patientName = h[kPatientName];
  m.patientId = h[kPatientId];
  m.studyUid = h[kStudyUid];
  m.studyDescription = h[kStudyDescription];
  m.studyDate = h[kStudyDate];
  m.seriesUid = h[kSeriesUid];
  m.seriesNumber = h[kSeriesNumber];
  m.seriesDescription = h[kSeriesDescription];
  m.manufacturer = h[kManufacturer];
  modality = h[kModality];
}

DicomSeriesInfo seriesInfo(const std::vector<const FileHeader*>& files) {
  DicomSeriesInfo info;
  const Ordering o = orderSlices(files);
  const FileHeader& first = *files[o.order.front()];
  info.seriesUid = first[kSeriesUid];
  info.studyUid = first[kStudyUid];
  info.patientName = first[kPatientName];
  info.patientId = first[kPatientId];
  info.studyDescription = first[kStudyDescription];
  info.studyDate = first[kStudyDate];
  info.seriesDescription = first[kSeriesDescription];
  info.seriesNumber = first[kSeriesNumber];
  info.modality = first[kModality];
  info.rows = parseInt(first[kRows], 0);
  info.columns = parseInt(first[kColumns], 0);
  info.sliceCount = static_cast<int>(files.size());
  for (std::size_t i : o.order) info.files.push_back(files[i]->file);
  return info;
}

std::string describeSeries(const DicomSeriesInfo& s) {
  std::string text = s.seriesUid + " (" + (s.modality.empty() ? "?" : s.modality) + ", " +
                     std::to_string(s.sliceCount) + (s.sliceCount == 1 ? " image" : " images");
  if (!s.seriesDescription.empty()) text += ", '" + s.seriesDescription + "'";
  return text + ")";
}

struct FolderScan {
  DicomFolderScan scan;
  std::vector<FileHeader> headers;
  std::map<std::string, std::vector<const FileHeader*>> bySeries;
};

Result<FolderScan> scanFolder(const std::string& folder, bool recursive, Progress progress) {
  std::error_code ec;
  const fs::file_status status = fs::status(folder, ec);
  if (ec || !fs::exists(status))
    return engine::makeError("cannot open folder " + inQuotes(folder) + ": no such folder");
  if (!fs::is_directory(status)) return engine::makeError(inQuotes(folder) + " is not a folder");
  std::vector<std::string> candidates;
  FolderScan result;
  const auto consider = [&](const fs::directory_entry& entry) {
    std::error_code e;
    if (!entry.is_regular_file(e)) return;
    ++result.scan.filesExamined;
    if (looksLikeDicom(entry.path().string())) {
      candidates.push_back(entry.path().string());
    } else {
      ++result.scan.filesNotDicom;
    }
  };
  const auto options = fs::directory_options::skip_permission_denied;
  if (recursive) {
    for (fs::recursive_directory_iterator it(folder, options, ec), end; !ec && it != end; it.increment(ec))
      consider(*it);
  } else {
    for (fs::directory_iterator it(folder, options, ec), end; !ec && it != end; it.increment(ec))
      consider(*it);
  }
  if (ec) return engine::makeError("cannot list folder " + inQuotes(folder) + ": " + ec.message());
  std::sort(candidates.begin(), candidates.end());
  auto headers = scanHeaders(candidates, progress, folder);
  if (!headers) return engine::makeError(headers.error());
  result.headers = std::move(headers).value();
  const std::string mediaStorageDirectory = "1.2.840.10008.1.3.10";  // DICOMDIR: an index, not an image
  for (const FileHeader& h : result.headers) {
    if (h.state == FileHeader::State::Crashed) {
      result.scan.warnings.push_back(inQuotes(h.file) + " skipped: " + h.problem);
    } else if (h.state == FileHeader::State::NotParsed) {
      ++result.scan.filesNotDicom;
    } else if (!h.isImage()) {
      const std::string sop = h[kSopClass].empty() ? h.mediaStorage : h[kSopClass];
      if (sop != mediaStorageDirectory) {
        result.scan.warnings.push_back(inQuotes(h.file) + " skipped: a DICOM file without an image (" +
                                       sopClassName(sop) + ")");
      }
    } else if (h[kSeriesUid].empty()) {
      result.scan.warnings.push_back(inQuotes(h.file) + " skipped: it has no SeriesInstanceUID");
    } else {
      result.bySeries[h[kSeriesUid]].push_back(&h);
    }
  }
  for (const auto& [uid, files] : result.bySeries) result.scan.series.push_back(seriesInfo(files));
  std::stable_sort(result.scan.series.begin(), result.scan.series.end(),
                   [](const DicomSeriesInfo& a, const DicomSeriesInfo& b) {
                     if (a.studyUid != b.studyUid) return a.studyUid < b.studyUid;
                     const int na = parseInt(a.seriesNumber, 0);
                     const int nb = parseInt(b.seriesNumber, 0);
                     if (na != nb) return na < nb;
                     return a.seriesUid < b.seriesUid;
                   });
  return result;
}

// The geometry, order and gap checks of one series; then the pixels.
Result<ImportResult> importSeries(const std::vector<const FileHeader*>& files, const std::string& source,
                                  bool singleFile, const ImportOptions& options, Progress progress) {
  ImportResult result;
  ImportReport& report = result.report;
  report.format = singleFile ? "DICOM" : "DICOM series";
  const FileHeader& first = *files.front();
  const int rows = parseInt(first[kRows], 0);
  const int cols = parseInt(first[kColumns], 0);
  if (rows <= 0 || cols <= 0) {
    return engine::makeError("cannot import " + inQuotes(first.file) + ": its image size (" +
                             first[kColumns] + "×" + first[kRows] + ") is not valid");
  }
  const int frames = std::max(1, parseInt(first[kFrames], 1));
  if (parseInt(first[kSamplesPerPixel], 1) != 1) {
    return engine::makeError("cannot import " + inQuotes(first.file) + ": it is a colour image (" +
                             first[kSamplesPerPixel] +
                             " samples per pixel); only greyscale images can be imported");
  }
  if (!singleFile) {
    for (const FileHeader* f : files) {
      if (parseInt((*f)[kRows], 0) != rows || parseInt((*f)[kColumns], 0) != cols) {
        return engine::makeError("cannot import series " + first[kSeriesUid] + " from " + inQuotes(source) +
                                 ": " + inQuotes(f->file) + " is " + (*f)[kColumns] + "×" + (*f)[kRows] +
                                 " pixels, " + inQuotes(first.file) + " is " + std::to_string(cols) + "×" +
                                 std::to_string(rows));
      }
      if (parseInt((*f)[kFrames], 1) > 1) {
        return engine::makeError("cannot import series " + first[kSeriesUid] + " from " + inQuotes(source) +
                                 ": " + inQuotes(f->file) + " holds " + (*f)[kFrames] +
                                 " frames; import multi-frame files one by one");
      }
    }
  }
  // Orientation must be the same for every slice: a localizer or a radial series cannot be stacked.
  const std::vector<double> cos0 = parseDecimals(first[kOrientation], 6);
  if (!singleFile && files.size() > 1) {
    for (const FileHeader* f : files) {
      const std::vector<double> c = parseDecimals((*f)[kOrientation], 6);
      bool same = c.size() == 6 && cos0.size() == 6;
      for (std::size_t i = 0; same && i < 6; ++i) same = std::abs(c[i] - cos0[i]) < 1e-4;
      if (!same && !cos0.empty() && !c.empty()) {
        return engine::makeError("cannot import series " + first[kSeriesUid] + " from " + inQuotes(source) +
                                 ": its slices have different orientations (ImageOrientationPatient of " +
                                 inQuotes(fileName(f->file)) + " is " + (*f)[kOrientation] + ", of " +
                                 inQuotes(fileName(first.file)) + " " + first[kOrientation] +
                                 "): a localizer or a multi-planar series cannot be stacked into one volume");
      }
    }
  }
  const Ordering ordering = orderSlices(files);
  std::vector<std::string> ordered;
  for (std::size_t i : ordering.order) ordered.push_back(files[i]->file);
  report.files = ordered;
  report.slicePositions = ordering.positions;
  const std::size_t n = files.size();
  double nominal = 0.0;
  if (!singleFile && n > 1) {
    if (!ordering.byPosition) {
      report.warnings.push_back(
          "the slices have no usable ImagePositionPatient/ImageOrientationPatient: they are "
          "stacked in InstanceNumber order with the slice thickness as spacing");
    } else {
      const auto& s = ordering.positions;
      std::vector<double> d(n - 1);
      for (std::size_t i = 0; i + 1 < n; ++i) d[i] = s[i + 1] - s[i];
      for (std::size_t i = 0; i + 1 < n; ++i) {
        if (d[i] < 1e-3) {
          return engine::makeError(
              "cannot import series " + first[kSeriesUid] + " from " + inQuotes(source) + ": " +
              inQuotes(fileName(ordered[i])) + " and " + inQuotes(fileName(ordered[i + 1])) +
              " are at the same position (" + mm(s[i]) +
              " mm along the normal): the series holds several acquisitions (echoes, phases or repeats)");
        }
      }
      std::vector<double> sorted = d;
      std::sort(sorted.begin(), sorted.end());
      const std::size_t m = sorted.size();
      nominal = m % 2 ? sorted[m / 2] : 0.5 * (sorted[m / 2 - 1] + sorted[m / 2]);
      const double tolerance = std::max(1e-3, 0.01 * nominal);
      for (std::size_t i = 0; i + 1 < n; ++i) {
        if (std::abs(d[i] - nominal) <= tolerance) continue;
        SliceGap gap;
        gap.sliceBefore = static_cast<int>(i);
        gap.positionBefore = s[i];
        gap.positionAfter = s[i + 1];
        gap.distance = d[i];
        gap.nominal = nominal;
        gap.missingSlices = std::max(0, static_cast<int>(std::lround(d[i] / nominal)) - 1);
        report.gaps.push_back(gap);
        const std::string where = " between the slices at " + mm(s[i]) + " mm and " + mm(s[i + 1]) +
                                  " mm along the normal (" + inQuotes(fileName(ordered[i])) + " and " +
                                  inQuotes(fileName(ordered[i + 1])) + ")";
        if (gap.missingSlices > 0) {
          report.warnings.push_back("missing slices: a gap of " + mm(d[i]) + " mm" + where + ", about " +
                                    std::to_string(gap.missingSlices) + " slices of " + mm(nominal) +
                                    " mm; the volume stacks every slice " + mm(nominal) +
                                    " mm apart, so the slices after the gap are " + mm(d[i] - nominal) +
                                    " mm from their true place");
        } else {
          report.warnings.push_back("uneven slice spacing: " + mm(d[i]) + " mm" + where +
                                    " where the others are " + mm(nominal) + " mm apart; the volume uses " +
                                    mm(nominal) + " mm");
        }
      }
      // Slices should lie along the normal; a sideways drift (gantry tilt) is not representable.
      Vec3 row, col, normal;
      if (orthonormalFrame(cos0, row, col, normal)) {
        const auto p0v = parseDecimals((*files[ordering.order[0]])[kPosition], 3);
        const Vec3 p0{p0v[0], p0v[1], p0v[2]};
        double drift = 0.0;
        for (std::size_t i = 1; i < n; ++i) {
          const auto pv = parseDecimals((*files[ordering.order[i]])[kPosition], 3);
          const Vec3 off = minus({pv[0], pv[1], pv[2]}, p0);
          drift = std::max(drift, norm(minus(off, scaled(normal, dot(off, normal)))));
        }
        if (drift > 0.01) {
          report.warnings.push_back(
              "the slices shift sideways by up to " + mm(drift) +
              " mm from one to the next (a tilted gantry?); the volume ignores the shift");
        }
      }
      if (!report.gaps.empty() && options.rejectUnevenSpacing) {
        std::string all;
        for (const std::string& w : report.warnings) all += "\n  " + w;
        return engine::makeError("cannot import series " + first[kSeriesUid] + " from " + inQuotes(source) +
                                 ": slices are missing or unevenly spaced:" + all);
      }
    }
  }
  // Pixels.
  const int depth = singleFile ? frames : static_cast<int>(n);
  Volume& volume = result.volume;
  volume.size = {cols, rows, depth};
  if (auto ok = checkMemory(static_cast<std::size_t>(cols) * rows * depth, source); !ok) {
    return engine::makeError(ok.error());
  }
  auto records = readSlices(ordered, rows, cols, singleFile ? frames : 1, volume, progress, source);
  if (!records) return engine::makeError(records.error());
  const SliceRecord& r0 = records->front();
  // Geometry: row/column/normal from slice 0 (as ITK orthogonalises them), origin = its position.
  Vec3 row, col, normal;
  if (!orthonormalFrame({r0.cosines.begin(), r0.cosines.end()}, row, col, normal)) {
    return engine::makeError("cannot import " + inQuotes(ordered.front()) +
                             ": its ImageOrientationPatient is degenerate");
  }
  for (int r = 0; r < 3; ++r) {  // (+ 0.0 turns −0 into 0)
    volume.direction[3 * r + 0] = row[r] + 0.0;
    volume.direction[3 * r + 1] = col[r] + 0.0;
    volume.direction[3 * r + 2] = normal[r] + 0.0;
  }
  volume.origin = r0.origin;
  volume.spacing = {r0.spacing[0], r0.spacing[1], r0.spacing[2]};
  const double thickness = [&] {
    const auto t = parseDecimals(first[kSliceThickness], 1);
    return t.empty() ? 0.0 : t[0];
  }();
  if (!singleFile && n > 1 && ordering.byPosition) {
    volume.spacing[2] = nominal;
  } else if (depth == 1 || !ordering.byPosition) {
    // One slice (or no positions): the slab the slice stands for.
    if (thickness > 0) volume.spacing[2] = thickness;
  }
  if (!(volume.spacing[0] > 0) || !(volume.spacing[1] > 0) || !(volume.spacing[2] > 0)) {
    return engine::makeError("cannot import " + inQuotes(source) + ": its pixel spacing (" +
                             mm(volume.spacing[0]) + ", " + mm(volume.spacing[1]) + ", " +
                             mm(volume.spacing[2]) + " mm) is not valid");
  }
  // Warnings about values and from GDCM.
  ConversionStats stats;
  std::map<std::string, std::vector<std::string>> gdcmWarnings;
  std::size_t rescaleDiffers = 0;
  for (std::size_t i = 0; i < records->size(); ++i) {
    const SliceRecord& r = (*records)[i];
    stats.add(r.stats);
    for (const std::string& m : gdcmMessages(r.gdcmLog)) gdcmWarnings[m].push_back(ordered[i]);
    if (r.slope != r0.slope || r.intercept != r0.intercept) ++rescaleDiffers;
  }
  if (rescaleDiffers > 0) {
    report.warnings.push_back("the rescale slope/intercept differs between slices (" +
                              std::to_string(rescaleDiffers) + " of " + std::to_string(records->size()) +
                              " differ from the first); each slice was rescaled with its own");
  }
  if (auto ok = describeConversion(stats, volume.voxelCount(), source, report.warnings); !ok) {
    return engine::makeError(ok.error());
  }
  for (const auto& [message, where] : gdcmWarnings) {
    report.warnings.push_back("GDCM: " + message + " (" + inQuotes(fileName(where.front())) +
                              (where.size() > 1 ? " and " + std::to_string(where.size() - 1) + " more" : "") +
                              ")");
  }
  fillMetadata(first, volume.metadata, volume.modality);
  volume.metadata.sourcePath = source;
  volume.metadata.sourceFormat = report.format;
  volume.metadata.warnings = report.warnings;
  return result;
}

}  // namespace

bool looksLikeDicom(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  char head[132] = {};
  in.read(head, sizeof head);
  const std::streamsize got = in.gcount();
  if (got == 132 && std::memcmp(head + 128, "DICM", 4) == 0) return true;
  if (got < 8) return false;
  // No preamble (old ACR-NEMA style): the first element is in group 0x0002 or 0x0008, either byte order.
  const auto le = static_cast<unsigned>(static_cast<unsigned char>(head[0])) |
                  (static_cast<unsigned>(static_cast<unsigned char>(head[1])) << 8);
  const auto be = (static_cast<unsigned>(static_cast<unsigned char>(head[0])) << 8) |
                  static_cast<unsigned>(static_cast<unsigned char>(head[1]));
  return le == 0x0002 || le == 0x0008 || be == 0x0002 || be == 0x0008;
}

Result<ImportResult> importDicomFolder(const std::string& folder, const ImportOptions& options) {
  Progress progress(options.progress, options.cancel);
  auto scanned = scanFolder(folder, options.recursive, progress.phase(0.0, 0.1));
  if (!scanned) return engine::makeError(scanned.error());
  const FolderScan& fsn = *scanned;
  const auto& series = fsn.scan.series;
  if (series.empty()) {
    std::string text = "no DICOM image series in folder " + inQuotes(folder) + " (" +
                       std::to_string(fsn.scan.filesExamined) + " files examined, " +
                       std::to_string(fsn.scan.filesNotDicom) + " not DICOM" +
                       (options.recursive ? "" : "; subfolders were not searched") + ")";
    for (const std::string& w : fsn.scan.warnings) text += "\n  " + w;
    return engine::makeError(text);
  }
  const DicomSeriesInfo* chosen = nullptr;
  if (!options.seriesUid.empty()) {
    for (const auto& s : series) {
      if (s.seriesUid == options.seriesUid) chosen = &s;
    }
    if (!chosen) {
      std::string text =
          "series " + options.seriesUid + " is not in folder " + inQuotes(folder) + "; it holds:";
      for (const auto& s : series) text += "\n  " + describeSeries(s);
      return engine::makeError(text);
    }
  } else if (series.size() > 1) {
    std::string text = "folder " + inQuotes(folder) + " holds " + std::to_string(series.size()) +
                       " DICOM series; choose one by its UID (--series UID):";
    for (const auto& s : series) text += "\n  " + describeSeries(s);
    return engine::makeError(text);
  } else {
    chosen = &series.front();
  }
  auto result =
      importSeries(fsn.bySeries.at(chosen->seriesUid), folder, false, options, progress.phase(0.1, 1.0));
  if (!result) return result;
  ImportResult out = std::move(result).value();
  out.report.seriesFound = series;
  for (const std::string& w : fsn.scan.warnings) {
    out.report.warnings.push_back(w);
    out.volume.metadata.warnings.push_back(w);
  }
  if (!progress.report(1.0)) return cancelledError(folder);
  return out;
}

Result<ImportResult> importDicomFile(const std::string& file, const ImportOptions& options) {
  Progress progress(options.progress, options.cancel);
  auto headers = scanHeaders({file}, progress.phase(0.0, 0.05), file);
  if (!headers) return engine::makeError(headers.error());
  const FileHeader& h = headers->front();
  if (h.state == FileHeader::State::Crashed) {
    return engine::makeError("cannot import " + inQuotes(file) + ": " + h.problem);
  }
  if (h.state == FileHeader::State::NotParsed) {
    return engine::makeError("cannot import " + inQuotes(file) + ": it is not a DICOM file (" + h.problem +
                             ")");
  }
  if (!h.isImage()) {
    return engine::makeError("cannot import " + inQuotes(file) + ": it is a DICOM file without an image (" +
                             sopClassName(h[kSopClass].empty() ? h.mediaStorage : h[kSopClass]) +
                             (h[kModality].empty() ? "" : ", modality " + h[kModality]) + ")");
  }
  auto result = importSeries({&h}, file, true, options, progress.phase(0.05, 1.0));
  if (!result) return result;
  if (!progress.report(1.0)) return cancelledError(file);
  return result;
}

}  // namespace needlesteer::io::detail

namespace needlesteer::io {

Result<DicomFolderScan> scanDicomFolder(const std::string& folder, const ScanOptions& options) {
  detail::Progress progress(options.progress, options.cancel);
  auto scanned = detail::scanFolder(folder, options.recursive, progress);
  if (!scanned) return engine::makeError(scanned.error());
  return std::move(scanned.value().scan);
}

Result<std::vector<DicomSeriesInfo>> findDicomSeries(const std::string& folder, bool recursive) {
  ScanOptions options;
  options.recursive = recursive;
  auto scan = scanDicomFolder(folder, options);
  if (!scan) return engine::makeError(scan.error());
  if (scan->series.empty()) {
    std::string text = "no DICOM image series in folder '" + folder + "' (" +
                       std::to_string(scan->filesExamined) + " files examined, " +
                       std::to_string(scan->filesNotDicom) + " not DICOM)";
    for (const std::string& w : scan->warnings) text += "\n  " + w;
    return engine::makeError(text);
  }
  return std::move(scan.value().series);
}

}  // namespace needlesteer::io
