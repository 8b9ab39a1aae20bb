// Writing a Volume: NRRD/MetaImage/NIfTI through ITK's ImageFileWriter, a DICOM series through GDCMImageIO.
// The ITK image borrows the Volume's buffer (an ImportImageContainer that does not own it): no copy.
#include <gdcmTrace.h>
#include <itkGDCMImageIO.h>
#include <itkImage.h>
#include <itkImageFileWriter.h>
#include <itkImportImageContainer.h>
#include <itkMetaDataObject.h>
#include <itkMetaImageIO.h>
#include <itkNiftiImageIO.h>
#include <itkNrrdImageIO.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "needlesteer/io/imaging/image_import.hpp"

namespace fs = std::filesystem;

namespace needlesteer::io {

namespace {

using ItkImage = itk::Image<Voxel, 3>;

std::string inQuotes(const std::string& path) { return "'" + path + "'"; }

std::string itkMessage(const itk::ExceptionObject& e) {
  std::string d = e.GetDescription();
  while (!d.empty() && (d.back() == '\n' || d.back() == ' ')) d.pop_back();
  return d.empty() ? std::string(e.what()) : d;
}

Status checkVolume(const Volume& v, const std::string& path) {
  const std::size_t expected = static_cast<std::size_t>(std::max(v.size[0], 0)) *
                               static_cast<std::size_t>(std::max(v.size[1], 0)) *
                               static_cast<std::size_t>(std::max(v.size[2], 0));
  if (v.size[0] <= 0 || v.size[1] <= 0 || v.size[2] <= 0 || v.voxels.size() != expected) {
    return engine::makeError("cannot write " + inQuotes(path) + ": the volume is " +
                             std::to_string(v.size[0]) + "×" + std::to_string(v.size[1]) + "×" +
                             std::to_string(v.size[2]) + " with " + std::to_string(v.voxels.size()) +
                             " voxels");
  }
  for (double s : v.spacing) {
    if (!(s > 0))
      return engine::makeError("cannot write " + inQuotes(path) + ": the spacing must be positive");
  }
  return Status::success();
}

// An ITK image over `count` voxels of `data` (not owned) with the given geometry.
ItkImage::Pointer wrap(const Voxel* data, const std::array<int, 3>& size, const Volume& geometry,
                       const std::array<double, 3>& origin) {
  auto image = ItkImage::New();
  ItkImage::RegionType region;
  region.SetSize({static_cast<itk::SizeValueType>(size[0]), static_cast<itk::SizeValueType>(size[1]),
                  static_cast<itk::SizeValueType>(size[2])});
  image->SetRegions(region);
  ItkImage::SpacingType spacing;
  ItkImage::PointType point;
  ItkImage::DirectionType direction;
  for (unsigned int i = 0; i < 3; ++i) {
    spacing[i] = geometry.spacing[i];
    point[i] = origin[i];
    for (unsigned int j = 0; j < 3; ++j) direction[i][j] = geometry.direction[3 * i + j];
  }
  image->SetSpacing(spacing);
  image->SetOrigin(point);
  image->SetDirection(direction);
  const std::size_t count = static_cast<std::size_t>(size[0]) * size[1] * size[2];
  // ITK's writers only read the buffer; the const_cast lets the container borrow it.
  image->GetPixelContainer()->SetImportPointer(const_cast<Voxel*>(data), count, false);
  return image;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// A DICOM UID under 2.25 (UUID-derived) from a seed: the same seed gives the same UIDs.
std::string derivedUid(unsigned long long seed, unsigned long long salt) {
  auto mix = [](unsigned long long x) {  // splitmix64
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
  };
  return "2.25." + std::to_string(mix(mix(seed) ^ salt));
}

std::string decimal(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace

Status writeVolume(const Volume& volume, const std::string& path) {
  if (auto ok = checkVolume(volume, path); !ok) return ok;
  const std::string name = lower(fs::path(path).filename().string());
  const auto endsWith = [&](const std::string& e) {
    return name.size() > e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0;
  };
  itk::ImageIOBase::Pointer io;
  if (endsWith(".nrrd") || endsWith(".nhdr")) {
    io = itk::NrrdImageIO::New();
  } else if (endsWith(".mha") || endsWith(".mhd")) {
    io = itk::MetaImageIO::New();
  } else if (endsWith(".nii") || endsWith(".nii.gz")) {
    io = itk::NiftiImageIO::New();
  } else {
    return engine::makeError("cannot write " + inQuotes(path) +
                             ": unsupported file type (write .nrrd, .nhdr, .mha, .mhd, .nii or .nii.gz)");
  }
  try {
    auto image = wrap(volume.voxels.data(), volume.size, volume, volume.origin);
    auto writer = itk::ImageFileWriter<ItkImage>::New();
    writer->SetImageIO(io);
    writer->SetFileName(path);
    writer->SetInput(image);
    writer->SetUseCompression(!endsWith(".nii"));
    writer->Update();
  } catch (const itk::ExceptionObject& e) {
    return engine::makeError("cannot write " + inQuotes(path) + ": " + itkMessage(e));
  }
  return Status::success();
}

Status writeDicomSeries(const Volume& volume, const std::string& folder, const DicomWriteOptions& options) {
  if (auto ok = checkVolume(volume, folder); !ok) return ok;
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) return engine::makeError("cannot create folder " + inQuotes(folder) + ": " + ec.message());
  const std::string studyUid = options.studyUid.empty() ? derivedUid(options.uidSeed, 1) : options.studyUid;
  const std::string seriesUid =
      options.seriesUid.empty() ? derivedUid(options.uidSeed, 2) : options.seriesUid;
  const std::string frameUid =
      options.frameOfReferenceUid.empty() ? derivedUid(options.uidSeed, 3) : options.frameOfReferenceUid;
  const std::string sopClass = options.modality == "CT"   ? "1.2.840.10008.5.1.4.1.1.2"
                               : options.modality == "MR" ? "1.2.840.10008.5.1.4.1.1.4"
                                                          : "1.2.840.10008.5.1.4.1.1.7";
  const std::array<int, 3> sliceSize{volume.size[0], volume.size[1], 1};
  const std::size_t perSlice = static_cast<std::size_t>(volume.size[0]) * volume.size[1];
  const double normal[3] = {volume.direction[2], volume.direction[5], volume.direction[8]};
  // GDCM warns on the way (e.g. about the Photometric Interpretation it inserts itself): keep it off stderr,
  // and add it to the message if the write fails.
  std::ostringstream gdcmLog;
  std::ostream& previousWarnings = gdcm::Trace::GetWarningStream();
  std::ostream& previousErrors = gdcm::Trace::GetErrorStream();
  gdcm::Trace::SetWarningStream(gdcmLog);
  gdcm::Trace::SetErrorStream(gdcmLog);
  struct Restore {
    std::ostream& w;
    std::ostream& e;
    ~Restore() {
      gdcm::Trace::SetWarningStream(w);
      gdcm::Trace::SetErrorStream(e);
    }
  } restore{previousWarnings, previousErrors};
  try {
    auto io = itk::GDCMImageIO::New();
    io->KeepOriginalUIDOn();  // ours, derived from the seed, not random ones
    for (int k = 0; k < volume.size[2]; ++k) {
      const std::array<double, 3> origin = volume.indexToPhysical({0.0, 0.0, static_cast<double>(k)});
      auto image = wrap(volume.voxels.data() + perSlice * k, sliceSize, volume, origin);
      itk::MetaDataDictionary dict;
      const auto put = [&](const char* key, const std::string& value) {
        itk::EncapsulateMetaData<std::string>(dict, key, value);
      };
      put("0008|0016", sopClass);
      put("0008|0018", seriesUid + "." + std::to_string(k + 1));
      put("0008|0008", "DERIVED\\SECONDARY\\AXIAL");
      put("0008|0060", options.modality);
      put("0008|0070", options.manufacturer);
      if (!options.studyDate.empty()) {
        put("0008|0020", options.studyDate);
        put("0008|0030", options.studyTime.empty() ? "000000" : options.studyTime);
      }
      put("0008|1030", options.studyDescription);
      put("0008|103e", options.seriesDescription);
      put("0010|0010", options.patientName);
      put("0010|0020", options.patientId);
      put("0020|000d", studyUid);
      put("0020|000e", seriesUid);
      put("0020|0052", frameUid);
      put("0020|0011", std::to_string(options.seriesNumber));
      put("0020|0013", std::to_string(k + 1));
      put("0020|1041", decimal(origin[0] * normal[0] + origin[1] * normal[1] + origin[2] * normal[2]));
      put("0018|0050", decimal(volume.spacing[2]));
      put("0018|0088", decimal(volume.spacing[2]));
      put("0028|1052", decimal(options.rescaleIntercept));
      put("0028|1053", "1");
      put("0028|1054", "HU");
      io->SetMetaDataDictionary(dict);
      char name[64];
      std::snprintf(name, sizeof name, "_%04d.dcm", k);
      const std::string file = (fs::path(folder) / (options.filePrefix + name)).string();
      auto writer = itk::ImageFileWriter<ItkImage>::New();
      writer->SetImageIO(io);
      writer->UseInputMetaDataDictionaryOff();
      writer->SetFileName(file);
      writer->SetInput(image);
      writer->Update();
    }
  } catch (const itk::ExceptionObject& e) {
    return engine::makeError("cannot write the DICOM series into " + inQuotes(folder) + ": " + itkMessage(e) +
                             (gdcmLog.str().empty() ? "" : " (GDCM: " + gdcmLog.str() + ")"));
  }
  return Status::success();
}

}  // namespace needlesteer::io
