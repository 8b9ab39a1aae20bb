// importImage: dispatch by path (folder → DICOM series; file → by extension or DICOM magic), and the
// single-file formats through ITK's ImageIO classes. Reading through the ImageIO (not an ImageFileReader)
// puts an int16 file straight into the Volume's buffer: no second copy of a large volume.
#include <itkImageIOBase.h>
#include <itkMetaImageIO.h>
#include <itkNiftiImageIO.h>
#include <itkNrrdImageIO.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "import_detail.hpp"

namespace fs = std::filesystem;

namespace needlesteer::io {

namespace detail {

Status describeConversion(const ConversionStats& stats, std::size_t voxelCount, const std::string& path,
                          std::vector<std::string>& warnings) {
  const auto fraction = [&](std::int64_t n) {
    std::ostringstream s;
    s.precision(3);
    s << (100.0 * static_cast<double>(n) / static_cast<double>(std::max<std::size_t>(voxelCount, 1))) << "%";
    return s.str();
  };
  if (stats.rounded > 0) {
    std::ostringstream s;
    s.precision(3);
    s << stats.largestRounding;
    warnings.push_back(std::to_string(stats.rounded) + " voxel values (" + fraction(stats.rounded) +
                       ") were not integers and were rounded (by up to " + s.str() + ")");
  }
  if (stats.clamped > 0) {
    const std::string what = std::to_string(stats.clamped) + " voxel values (" + fraction(stats.clamped) +
                             ") lie outside −32768…32767 (or are not numbers)";
    if (static_cast<double>(stats.clamped) > 0.01 * static_cast<double>(voxelCount)) {
      return engine::makeError("cannot import '" + path + "': " + what +
                               ", the range NeedleSteer stores: is it a CT in Hounsfield units?");
    }
    warnings.push_back(what + " and were clamped");
  }
  return Status::success();
}

Status checkMemory(std::size_t voxelCount, const std::string& path) {
  const double needed = static_cast<double>(voxelCount) * sizeof(Voxel);
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  double kib = 0;
  std::string unit;
  while (meminfo >> key >> kib >> unit) {
    if (key == "MemAvailable:") {
      const double available = kib * 1024.0;
      if (needed > available) {
        std::ostringstream s;
        s.precision(4);
        s << "cannot import '" << path << "': its " << voxelCount << " voxels need " << needed / 1048576.0
          << " MiB, only " << available / 1048576.0 << " MiB of memory are available";
        return engine::makeError(s.str());
      }
      break;
    }
  }
  return Status::success();
}

}  // namespace detail

namespace {

std::string inQuotes(const std::string& path) { return "'" + path + "'"; }

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

enum class Format { Nrrd, MetaImage, Nifti, Dicom, Unknown };

Format formatOf(const std::string& path, std::string& extension) {
  const std::string name = lower(fs::path(path).filename().string());
  const auto endsWith = [&](const std::string& e) {
    return name.size() > e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0;
  };
  for (const char* e : {".nii.gz", ".nrrd", ".nhdr", ".mha", ".mhd", ".nii", ".dcm", ".dicom", ".ima"}) {
    if (endsWith(e)) {
      extension = e;
      break;
    }
  }
  if (extension.empty()) extension = lower(fs::path(path).extension().string());
  if (extension == ".nrrd" || extension == ".nhdr") return Format::Nrrd;
  if (extension == ".mha" || extension == ".mhd") return Format::MetaImage;
  if (extension == ".nii" || extension == ".nii.gz") return Format::Nifti;
  if (extension == ".dcm" || extension == ".dicom" || extension == ".ima") return Format::Dicom;
  return Format::Unknown;
}

const char* formatName(Format f) {
  switch (f) {
    case Format::Nrrd:
      return "NRRD";
    case Format::MetaImage:
      return "MetaImage";
    case Format::Nifti:
      return "NIfTI";
    case Format::Dicom:
      return "DICOM";
    case Format::Unknown:
      break;
  }
  return "unknown";
}

// ITK's description without "ITK ERROR: NrrdImageIO(0x…): "; for teem's multi-line reports, the last,
// most specific line ("_nrrdEncodingRaw_read: fread got only 30000 … not 56797").
std::string itkMessage(const itk::ExceptionObject& e) {
  std::string d = e.GetDescription();
  if (d.empty()) d = e.what();
  std::vector<std::string> lines;
  std::stringstream in(d);
  std::string line;
  while (std::getline(in, line)) {
    while (!line.empty() && (line.back() == ' ' || line.back() == '\r')) line.pop_back();
    if (!line.empty()) lines.push_back(line);
  }
  if (lines.empty()) return "unknown error";
  std::string text = lines.size() > 1 ? lines.back() : lines.front();
  for (const char* prefix : {"ITK ERROR: ", "itk::ERROR: "}) {
    if (text.rfind(prefix, 0) == 0) {
      const std::size_t close = text.find("): ");
      text = close == std::string::npos ? text.substr(std::strlen(prefix)) : text.substr(close + 3);
    }
  }
  if (text.rfind('[', 0) == 0 && text.find("] ") != std::string::npos)
    text = text.substr(text.find("] ") + 2);
  const std::size_t colon = text.find(": ");
  if (colon != std::string::npos && text.substr(0, colon).find(' ') == std::string::npos &&
      (text[0] == '_' || std::islower(static_cast<unsigned char>(text[0])))) {
    text = text.substr(colon + 2);  // teem's function name
  }
  return text;
}

// MetaIO reports a short or corrupt data file on std::cerr and reads on regardless: listen to it while
// reading. (Process-wide: text other threads write to std::cerr meanwhile goes to the message too.)
class CerrCapture {
 public:
  CerrCapture() : previous_(std::cerr.rdbuf(buffer_.rdbuf())) {}
  ~CerrCapture() { std::cerr.rdbuf(previous_); }
  std::string text() const { return buffer_.str(); }

 private:
  std::ostringstream buffer_;
  std::streambuf* previous_;
};

std::string oneLine(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  }
  std::string out;
  for (char c : text) {
    if (c == ' ' && (out.empty() || out.back() == ' ')) continue;
    out += c;
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

// A data file named by a header that is a device or a pipe (/dev/zero, /dev/urandom): never read.
constexpr long long kNotARegularFile = -2;

// The size of a header's detached data file (relative to the header's folder): kNotARegularFile for a
// device or a pipe, −1 for a name that is a pattern or a list, or a file that cannot be sized.
long long dataFileBytes(const std::string& dataFile, const std::string& header) {
  if (dataFile.empty() || dataFile == "LIST" || dataFile.find('%') != std::string::npos ||
      dataFile.find(' ') != std::string::npos)
    return -1;
  std::error_code ec;
  fs::path data = dataFile;
  if (data.is_relative()) data = fs::path(header).parent_path() / data;
  if (fs::exists(data, ec) && !fs::is_regular_file(data, ec)) return kNotARegularFile;
  const auto size = fs::file_size(data, ec);
  return ec ? -1 : static_cast<long long>(size);
}

// For uncompressed MetaImage data: the bytes the data file holds, or −1 when that cannot be told.
long long metaImageDataBytes(itk::MetaImageIO& io, const std::string& header) {
  MetaImage* meta = io.GetMetaImagePointer();
  if (!meta || meta->CompressedData() || !meta->BinaryData()) return -1;
  const std::string dataFile = meta->ElementDataFileName();
  std::error_code ec;
  if (dataFile == "LOCAL") {
    // The data follow the line "ElementDataFile = LOCAL".
    std::ifstream in(header, std::ios::binary);
    std::string head(1 << 16, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(in.gcount()));
    const std::size_t key = head.find("ElementDataFile");
    const std::size_t eol = key == std::string::npos ? std::string::npos : head.find('\n', key);
    if (eol == std::string::npos) return -1;
    const auto size = fs::file_size(header, ec);
    return ec ? -1 : static_cast<long long>(size) - static_cast<long long>(eol + 1);
  }
  if (meta->HeaderSize() < 0) return -1;
  const long long size = dataFileBytes(dataFile, header);
  return size < 0 ? size : size - meta->HeaderSize();
}

// NRRD (docs: teem's format definition): the most voxel bytes the file, or its detached data file, can
// hold, read from the header before ITK allocates anything: raw data hold their size; gzip at most
// 1032 times its size (deflate's largest ratio); ASCII at most one value per 2 characters (times the
// component size). −1 when that cannot be told (bzip2, hex, byte or line skips, a list of files).
long long nrrdDataBytes(const std::string& path, std::size_t componentSize) {
  std::ifstream in(path, std::ios::binary);
  std::string head(1 << 16, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  if (head.rfind("NRRD", 0) != 0) return -1;
  std::string encoding = "raw", dataFile;
  std::size_t end = std::string::npos, at = 0;
  while (at < head.size()) {
    const std::size_t eol = head.find('\n', at);
    if (eol == std::string::npos) return -1;
    std::string line = head.substr(at, eol - at);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    at = eol + 1;
    if (line.empty()) {
      end = at;
      break;
    }
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos || line[0] == '#') continue;
    std::string key = line.substr(0, colon), value = line.substr(colon + 1);
    if (key.find(":=") != std::string::npos || (!value.empty() && value[0] == '=')) continue;  // key/value pairs
    value.erase(0, value.find_first_not_of(' '));
    if (key == "encoding") encoding = value;
    if (key == "data file" || key == "datafile") dataFile = value;
    if (key == "byte skip" || key == "byteskip" || key == "line skip" || key == "lineskip") return -1;
  }
  std::error_code ec;
  long long size = -1;
  if (!dataFile.empty()) {
    size = dataFileBytes(dataFile, path);
    if (size < 0) return size;
  } else {
    if (end == std::string::npos) return -1;
    const auto s = fs::file_size(path, ec);
    if (ec) return -1;
    size = static_cast<long long>(s) - static_cast<long long>(end);
  }
  if (encoding == "raw") return size;
  if (encoding == "gzip" || encoding == "gz") return size * 1032;
  if (encoding == "ascii" || encoding == "text" || encoding == "txt")
    return (size + 1) / 2 * static_cast<long long>(componentSize);
  return -1;
}

// NIfTI readers take a short (or cut gzip) file without complaint: count the voxel bytes it really holds.
// Returns {held, needed} from the header's dim/bitpix/vox_offset, or {-1, -1} when that cannot be told.
std::pair<long long, long long> niftiDataBytes(const std::string& path) {
  gzFile f = gzopen(path.c_str(), "rb");  // reads uncompressed files as they are
  if (!f) return {-1, -1};
  std::vector<unsigned char> buffer(1 << 20);
  const int got = gzread(f, buffer.data(), 540);
  const auto readInt = [&](std::size_t at, int bytes, bool swap) {
    unsigned long long v = 0;
    for (int b = 0; b < bytes; ++b) {
      const int index = swap ? b : bytes - 1 - b;
      v = (v << 8) | buffer[at + static_cast<std::size_t>(index)];
    }
    return v;
  };
  long long voxOffset = -1;
  long long needed = -1;
  if (got >= 348) {
    for (bool swap : {false, true}) {
      const auto sizeofHdr = readInt(0, 4, swap);
      if (sizeofHdr == 348 && std::memcmp(buffer.data() + 344, "n+1", 3) == 0) {
        long long n = 1;
        const auto dims = static_cast<int>(static_cast<std::int16_t>(readInt(40, 2, swap)));
        for (int d = 1; d <= std::clamp(dims, 1, 7); ++d) {
          n *= std::max<long long>(1, static_cast<std::int16_t>(readInt(40 + 2 * d, 2, swap)));
        }
        const auto bitpix = static_cast<std::int16_t>(readInt(72, 2, swap));
        const auto offsetBits = static_cast<std::uint32_t>(readInt(108, 4, swap));
        float offset = 0;
        std::memcpy(&offset, &offsetBits, sizeof offset);
        voxOffset = static_cast<long long>(offset);
        needed = n * bitpix / 8;
      } else if (sizeofHdr == 540 && got >= 540 && std::memcmp(buffer.data() + 4, "n+2", 3) == 0) {
        long long n = 1;
        const auto dims = static_cast<long long>(readInt(16, 8, swap));
        for (long long d = 1; d <= std::clamp(dims, 1LL, 7LL); ++d) {
          n *= std::max<long long>(
              1, static_cast<long long>(readInt(16 + 8 * static_cast<std::size_t>(d), 8, swap)));
        }
        const auto bitpix = static_cast<std::int16_t>(readInt(14, 2, swap));
        voxOffset = static_cast<long long>(readInt(168, 8, swap));
        needed = n * bitpix / 8;
      }
      if (needed >= 0) break;
    }
  }
  if (needed < 0 || voxOffset < 0 || got < 0) {
    gzclose(f);
    return {-1, -1};
  }
  long long total = got;
  for (;;) {
    const int r = gzread(f, buffer.data(), static_cast<unsigned>(buffer.size()));
    if (r <= 0) break;  // end, or a damaged stream: what was read so far is what it holds
    total += r;
  }
  gzclose(f);
  return {std::max(0LL, total - voxOffset), needed};
}

template <typename T>
void convertBuffer(const char* raw, std::size_t count, Voxel* out, detail::ConversionStats& stats) {
  detail::convertToHu<T>(raw, count, 1.0, 0.0, out, stats);
}

Result<ImportResult> importWithItk(const std::string& path, Format format, const ImportOptions& options) {
  detail::Progress progress(options.progress, options.cancel);
  const std::string kind = formatName(format);
  itk::ImageIOBase::Pointer io;
  switch (format) {
    case Format::Nrrd:
      io = itk::NrrdImageIO::New();
      break;
    case Format::MetaImage:
      io = itk::MetaImageIO::New();
      break;
    default:
      io = itk::NiftiImageIO::New();
      break;
  }
  if (!progress.report(0.0)) return detail::cancelledError(path);
  ImportResult result;
  ImportReport& report = result.report;
  report.format = kind;
  report.files = {path};
  Volume& volume = result.volume;
  try {
    if (!io->CanReadFile(path.c_str())) {
      return engine::makeError("cannot import " + inQuotes(path) + ": it is not a valid " + kind + " file");
    }
    io->SetFileName(path);
    io->ReadImageInformation();
    const unsigned int nd = io->GetNumberOfDimensions();
    if (nd < 2) {
      return engine::makeError("cannot import " + inQuotes(path) + ": it is a " + std::to_string(nd) +
                               "-D image; only 2-D and 3-D images can be imported");
    }
    for (unsigned int d = 3; d < nd; ++d) {
      if (io->GetDimensions(d) != 1) {
        return engine::makeError("cannot import " + inQuotes(path) + ": it is a " + std::to_string(nd) +
                                 "-D image (" + std::to_string(io->GetDimensions(d)) + " along axis " +
                                 std::to_string(d) + "); only one 3-D volume can be imported");
      }
    }
    if (io->GetNumberOfComponents() != 1) {
      return engine::makeError("cannot import " + inQuotes(path) + ": it has " +
                               std::to_string(io->GetNumberOfComponents()) + " components per voxel (" +
                               itk::ImageIOBase::GetPixelTypeAsString(io->GetPixelType()) +
                               "); only scalar images can be imported");
    }
    // Geometry exactly as ITK's ImageFileReader sets it for a 3-D image.
    for (int i = 0; i < 3; ++i) {
      const bool present = static_cast<unsigned int>(i) < nd;
      volume.size[i] = present ? static_cast<int>(io->GetDimensions(i)) : 1;
      volume.spacing[i] = present ? io->GetSpacing(i) : 1.0;
      volume.origin[i] = present ? io->GetOrigin(i) : 0.0;
      const std::vector<double> axis = present ? io->GetDirection(i) : std::vector<double>();
      for (int j = 0; j < 3; ++j) {
        double v = 0.0;
        if (present) {
          v = static_cast<std::size_t>(j) < axis.size() && static_cast<unsigned int>(j) < nd ? axis[j] : 0.0;
        } else {
          v = i == j ? 1.0 : 0.0;
        }
        volume.direction[3 * j + i] = v;
      }
      if (volume.spacing[i] < 0) {  // a negative spacing is a flipped axis
        volume.spacing[i] = -volume.spacing[i];
        for (int j = 0; j < 3; ++j) volume.direction[3 * j + i] = -volume.direction[3 * j + i];
      }
      if (!(volume.spacing[i] > 0) || volume.size[i] <= 0) {
        return engine::makeError("cannot import " + inQuotes(path) + ": axis " + std::to_string(i) + " has " +
                                 std::to_string(volume.size[i]) + " voxels " + "and spacing " +
                                 std::to_string(volume.spacing[i]) + " mm");
      }
    }
    for (double& d : volume.direction) d += 0.0;  // −0 → 0: nothing downstream should print "-0"
    const auto& D = volume.direction;
    const double det = D[0] * (D[4] * D[8] - D[5] * D[7]) - D[1] * (D[3] * D[8] - D[5] * D[6]) +
                       D[2] * (D[3] * D[7] - D[4] * D[6]);
    if (!(std::abs(det) > 1e-9)) {
      return engine::makeError("cannot import " + inQuotes(path) + ": its direction matrix is degenerate");
    }
    if (!progress.report(0.05)) return detail::cancelledError(path);
    const std::size_t count =
        static_cast<std::size_t>(volume.size[0]) * static_cast<std::size_t>(volume.size[1]) * volume.size[2];
    itk::ImageIORegion region(nd);
    for (unsigned int d = 0; d < nd; ++d) {
      region.SetIndex(d, 0);
      region.SetSize(d, io->GetDimensions(d));
    }
    io->SetIORegion(region);
    const std::size_t bytes = static_cast<std::size_t>(io->GetImageSizeInBytes());
    const std::size_t componentSize = io->GetComponentSize();
    if (bytes != count * componentSize) {
      return engine::makeError("cannot import " + inQuotes(path) + ": its header describes " +
                               std::to_string(bytes) + " bytes for " + std::to_string(count) + " voxels");
    }
    using IOC = itk::IOComponentEnum;
    const IOC type = io->GetComponentType();
    // Other types than int16 pass through a buffer of their own type first.
    const std::size_t staged = type == IOC::SHORT ? 0 : (bytes + sizeof(Voxel) - 1) / sizeof(Voxel);
    // What the file can hold, before anything is allocated (a 100-byte data file under a header of
    // 60000 × 60000 voxels took 7.1 GB and 35 s before it was found truncated).
    if (format == Format::MetaImage || format == Format::Nrrd) {
      const long long available = format == Format::MetaImage
                                      ? metaImageDataBytes(static_cast<itk::MetaImageIO&>(*io), path)
                                      : nrrdDataBytes(path, componentSize);
      if (available == kNotARegularFile) {
        return engine::makeError("cannot import " + inQuotes(path) +
                                 ": its data file is not a regular file (a device or a pipe is never read)");
      }
      if (available >= 0 && static_cast<std::size_t>(available) < bytes) {
        return engine::makeError("cannot import " + inQuotes(path) +
                                 ": it is truncated: its data can hold at most " + std::to_string(available) +
                                 " bytes, the header announces " + std::to_string(bytes));
      }
    }
    if (format == Format::Nifti) {
      const auto [held, needed] = niftiDataBytes(path);
      if (held >= 0 && held < needed) {
        return engine::makeError("cannot import " + inQuotes(path) + ": it is truncated: it holds " +
                                 std::to_string(held) + " bytes of voxel data, its header announces " +
                                 std::to_string(needed));
      }
    }
    if (auto ok = detail::checkMemory(count + staged, path); !ok) return engine::makeError(ok.error());
    try {
      volume.voxels.resize(count);
    } catch (const std::bad_alloc&) {
      return engine::makeError("cannot import " + inQuotes(path) + ": not enough memory for " +
                               std::to_string(count) + " voxels");
    }
    detail::ConversionStats stats;
    std::unique_ptr<char[]> raw;
    {
      std::optional<CerrCapture> capture;
      if (format == Format::MetaImage) capture.emplace();
      if (type == IOC::SHORT) {
        io->Read(volume.voxels.data());
      } else {
        raw.reset(new char[bytes]);
        io->Read(raw.get());
      }
      if (capture) {
        const std::string said = oneLine(capture->text());
        if (!said.empty()) {
          return engine::makeError("cannot import " + inQuotes(path) +
                                   ": its data cannot be read (MetaIO: " + said + ")");
        }
      }
    }
    if (type != IOC::SHORT) {
      if (!progress.report(0.8)) return detail::cancelledError(path);
      Voxel* out = volume.voxels.data();
      switch (type) {
        case IOC::UCHAR:
          convertBuffer<unsigned char>(raw.get(), count, out, stats);
          break;
        case IOC::CHAR:
          convertBuffer<signed char>(raw.get(), count, out, stats);
          break;
        case IOC::USHORT:
          convertBuffer<unsigned short>(raw.get(), count, out, stats);
          break;
        case IOC::UINT:
          convertBuffer<unsigned int>(raw.get(), count, out, stats);
          break;
        case IOC::INT:
          convertBuffer<int>(raw.get(), count, out, stats);
          break;
        case IOC::ULONG:
          convertBuffer<unsigned long>(raw.get(), count, out, stats);
          break;
        case IOC::LONG:
          convertBuffer<long>(raw.get(), count, out, stats);
          break;
        case IOC::ULONGLONG:
          convertBuffer<unsigned long long>(raw.get(), count, out, stats);
          break;
        case IOC::LONGLONG:
          convertBuffer<long long>(raw.get(), count, out, stats);
          break;
        case IOC::FLOAT:
          convertBuffer<float>(raw.get(), count, out, stats);
          break;
        case IOC::DOUBLE:
          convertBuffer<double>(raw.get(), count, out, stats);
          break;
        default:
          return engine::makeError("cannot import " + inQuotes(path) + ": its voxel type (" +
                                   itk::ImageIOBase::GetComponentTypeAsString(type) + ") is not supported");
      }
    }
    if (auto ok = detail::describeConversion(stats, count, path, report.warnings); !ok) {
      return engine::makeError(ok.error());
    }
  } catch (const itk::ExceptionObject& e) {
    return engine::makeError("cannot import " + inQuotes(path) + " as " + kind + ": " + itkMessage(e));
  } catch (const std::exception& e) {
    return engine::makeError("cannot import " + inQuotes(path) + " as " + kind + ": " + e.what());
  }
  volume.metadata.sourcePath = path;
  volume.metadata.sourceFormat = kind;
  volume.metadata.warnings = report.warnings;
  if (!progress.report(1.0)) return detail::cancelledError(path);
  return result;
}

}  // namespace

Result<ImportResult> importImageWithReport(const std::string& path, const ImportOptions& options) {
  if (path.empty()) return engine::makeError("cannot import: no file or folder given");
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) {
    return engine::makeError("cannot import " + inQuotes(path) + ": no such file or folder");
  }
  if (fs::is_directory(status)) return detail::importDicomFolder(path, options);
  if (!fs::is_regular_file(status))
    return engine::makeError("cannot import " + inQuotes(path) + ": not a regular file");
  const auto size = fs::file_size(path, ec);
  if (ec) return engine::makeError("cannot import " + inQuotes(path) + ": " + ec.message());
  if (size == 0)
    return engine::makeError("cannot import " + inQuotes(path) + ": the file is empty (0 bytes)");
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe)
      return engine::makeError("cannot import " + inQuotes(path) + ": it cannot be opened for reading");
  }
  std::string extension;
  const Format format = formatOf(path, extension);
  if (format == Format::Dicom || (format == Format::Unknown && detail::looksLikeDicom(path))) {
    return detail::importDicomFile(path, options);
  }
  if (format == Format::Unknown) {
    return engine::makeError(
        "cannot import " + inQuotes(path) + ": unsupported file type" +
        (extension.empty() ? std::string(" (no extension, and not DICOM)") : " '" + extension + "'") +
        "; NeedleSteer reads DICOM files and folders, .nrrd, .nhdr, .mha, .mhd, .nii and .nii.gz");
  }
  return importWithItk(path, format, options);
}

Result<Volume> importImage(const std::string& path, const ImportOptions& options) {
  auto result = importImageWithReport(path, options);
  if (!result) return engine::makeError(result.error());
  return std::move(result.value().volume);
}

}  // namespace needlesteer::io
