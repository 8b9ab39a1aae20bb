// The versions the libraries report at run time must be those of the installed Debian packages
// (read from dpkg, i.e. from outside NeedleSteer).
#include "needlesteer/io/common/library_versions.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <map>
#include <memory>
#include <string>

namespace {

std::string debianVersion(const std::string& package) {
  std::string cmd = "dpkg-query -W -f='${Version}' " + package + " 2>/dev/null";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  std::string out;
  std::array<char, 256> buf{};
  while (pipe && fgets(buf.data(), buf.size(), pipe.get())) out += buf.data();
  return out;
}

}  // namespace

TEST(LibraryVersions, MatchTheInstalledDebianPackages) {
  std::map<std::string, std::string> found;
  for (const auto& lib : needlesteer::io::libraryVersions()) found[lib.name] = lib.version;
  const std::map<std::string, std::string> packages = {
      {"VTK", "libvtk9-dev"},       {"ITK", "libinsighttoolkit5-dev"}, {"OpenCV", "libopencv-dev"},
      {"CGAL", "libcgal-dev"},      {"SQLite", "libsqlite3-dev"},      {"Eigen", "libeigen3-dev"},
      {"OpenIGTLink", "libopenigtlink-dev"}};
  for (const auto& [name, pkg] : packages) {
    const std::string deb = debianVersion(pkg);
    if (deb.empty()) GTEST_SKIP() << "dpkg-query cannot tell the version of " << pkg;
    ASSERT_TRUE(found.count(name)) << name;
    // The upstream part of the Debian version (e.g. "9.1.0" in "9.1.0+really9.1.0+dfsg2-5") must start
    // with what the library reports, up to its first space.
    const std::string reported = found[name].substr(0, found[name].find(' '));
    EXPECT_NE(deb.find(reported), std::string::npos) << name << " reports " << reported << ", Debian has " << deb;
  }
  EXPECT_EQ(found["CHOLMOD"].rfind("3.", 0), 0u) << "SuiteSparse 5.12 ships CHOLMOD 3.x, got " << found["CHOLMOD"];
}
