#pragma once
// Shared by the DICOM import's files (dicom_header, dicom_scan, dicom_decode and dicom_series.cpp): one
// file's header fields, the helpers that read them, and the steps from a folder scan to a volume's pixels.
#include <array>
#include <cstddef>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include "import_detail.hpp"

namespace needlesteer::io::detail {

// The header fields the scan reads (everything before the pixel data that import needs); their tags are
// kTags in dicom_header.cpp, in this order.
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

inline std::string inQuotes(const std::string& path) { return "'" + path + "'"; }

// ---------------------------------------------------------------------------------------------------
// dicom_header.cpp: header values, GDCM's log, and the headers of many files read in child processes.

// A DICOM multi-valued decimal string "a\b\c" → numbers; empty when a value is not a number or the count
// differs from `expected`.
std::vector<double> parseDecimals(const std::string& text, std::size_t expected);
int parseInt(const std::string& text, int fallback);
std::string sopClassName(const std::string& uid);
// GDCM's log is "Warning: In <source>, line N, function F\n<message>\n\n"; keep the messages.
std::vector<std::string> gdcmMessages(const std::string& log);
void silenceGdcmInto(std::ostringstream& log);
// Reads the headers of `files` (in child processes; one that dies on a file is restarted after it).
Result<std::vector<FileHeader>> scanHeaders(const std::vector<std::string>& files, Progress progress,
                                            const std::string& what);

// ---------------------------------------------------------------------------------------------------
// dicom_scan.cpp: the DICOM files of a folder, grouped into series.

struct FolderScan {
  DicomFolderScan scan;
  std::vector<FileHeader> headers;
  std::map<std::string, std::vector<const FileHeader*>> bySeries;
};

Result<FolderScan> scanFolder(const std::string& folder, bool recursive, Progress progress);
std::string describeSeries(const DicomSeriesInfo& s);

// ---------------------------------------------------------------------------------------------------
// dicom_series.cpp: slice order.

using Vec3 = std::array<double, 3>;

struct Ordering {
  std::vector<std::size_t> order;  // indices into the series' headers, in slice order
  std::vector<double> positions;   // along the normal, in slice order; empty when unknown
  bool byPosition = false;
};

// Orders by ImagePositionPatient · normal when every file has a position and they share an orientation,
// otherwise by InstanceNumber, then file name.
Ordering orderSlices(const std::vector<const FileHeader*>& files);

// ---------------------------------------------------------------------------------------------------
// dicom_decode.cpp: pixel data decoded in a child process, rescaled to HU.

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

// Reads `files` (already in slice order) into `volume.voxels` (allocated, rows·cols·frames per file).
Result<std::vector<SliceRecord>> readSlices(const std::vector<std::string>& files, int rows, int cols,
                                            int frames, Volume& volume, Progress progress,
                                            const std::string& what);

}  // namespace needlesteer::io::detail
