/// @file provenance.hpp
/// What code produced a run: resbed's release, the git commit it was built
/// from and whether the tree had uncommitted changes, the build type and the
/// versions of the libraries that decide its numbers (Fast DDS, Cyclone DDS,
/// SUNDIALS, Eigen). `resbed --version` prints it; every summary.json and
/// sweep table records it (docs/provenance in README "Provenance").
///
/// The release, build type and library versions are fixed at configure time
/// (provenance_config.cpp.in); the commit and dirty flag at build time
/// (cmake/ResbedRevision.cmake writes one small source file, only when they
/// change), so a commit recompiles one file, not the tree.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace resbed {

struct Provenance {
  std::string release;     ///< resbed's version (CMake project version), e.g. "0.1.0"
  std::string commit;      ///< git commit of the source tree ("unknown" outside a git checkout)
  bool dirty = false;      ///< tracked files differed from the commit when it was built
  std::string build_type;  ///< CMAKE_BUILD_TYPE
  std::string fastdds, cyclonedds, sundials, eigen;  ///< library versions found at configure time
};

/// This build's provenance.
const Provenance& provenance();
/// One line: "resbed 0.1.0 (commit 1a2b3c..., dirty; RelWithDebInfo; Fast DDS 2.9.1, ...)".
std::string provenance_text();
/// {"release", "commit", "dirty", "build_type", "fastdds", "cyclonedds", "sundials", "eigen"}.
nlohmann::json provenance_json();

namespace detail {
struct GitRevision {
  const char* commit;
  bool dirty;
};
GitRevision git_revision();  ///< generated at build time
Provenance configured_provenance();  ///< generated at configure time (without commit)
}  // namespace detail

}  // namespace resbed
