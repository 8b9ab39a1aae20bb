#include "needlesteer/io/common/library_versions.hpp"

#include <CGAL/version.h>
#include <cholmod.h>
#include <igtlConfigure.h>
#include <itkVersion.h>
#include <sqlite3.h>
#include <vtkVersion.h>

#include <Eigen/Core>
#include <opencv2/core/version.hpp>
#include <opencv2/core/utility.hpp>

#define NEEDLESTEER_STR2(x) #x
#define NEEDLESTEER_STR(x) NEEDLESTEER_STR2(x)

namespace needlesteer::io {

std::vector<LibraryVersion> libraryVersions() {
  int cholmod[3] = {0, 0, 0};
  cholmod_version(cholmod);
  return {
      {"Eigen", NEEDLESTEER_STR(EIGEN_WORLD_VERSION) "." NEEDLESTEER_STR(EIGEN_MAJOR_VERSION) "." NEEDLESTEER_STR(
           EIGEN_MINOR_VERSION)},
      {"CHOLMOD", std::to_string(cholmod[0]) + "." + std::to_string(cholmod[1]) + "." + std::to_string(cholmod[2])},
      {"VTK", vtkVersion::GetVTKVersion()},
      {"ITK", itk::Version::GetITKVersion()},
      {"OpenCV", cv::getVersionString()},
      {"CGAL", CGAL_VERSION_STR},
      {"OpenIGTLink", NEEDLESTEER_OPENIGTLINK_VERSION " (protocol " NEEDLESTEER_STR(OpenIGTLink_PROTOCOL_VERSION) ")"},
      {"SQLite", sqlite3_libversion()},
  };
}

}  // namespace needlesteer::io
