/// @file fmu_archive.hpp
/// An FMU file (a zip archive, FMI 2.0 section 2.2.1) read with libzip: its
/// entries, one entry's bytes, and its extraction into a folder.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "resbed/errors.hpp"

namespace resbed::fmu {

/// What is wrong with an FMU file or its model description (the plant kind
/// turns it into `file:line: plant.path: reason`).
class FmuError : public Error {
 public:
  using Error::Error;
};

class FmuArchive {
 public:
  /// Opens `path` read-only.
  /// @throws FmuError when the file is missing or not a zip archive.
  explicit FmuArchive(const std::string& path);
  ~FmuArchive();
  FmuArchive(const FmuArchive&) = delete;
  FmuArchive& operator=(const FmuArchive&) = delete;

  bool has(const std::string& entry) const;
  /// The bytes of `entry`. @throws FmuError if it is absent, larger than
  /// `max_bytes` or cannot be read.
  std::string read(const std::string& entry, std::size_t max_bytes) const;
  /// Writes every entry below `folder` (created), refusing entries whose
  /// names leave it (absolute, "..") . @throws FmuError.
  void extract_to(const std::string& folder) const;

 private:
  struct Zip;
  std::unique_ptr<Zip> zip_;
  std::string path_;
};

}  // namespace resbed::fmu
