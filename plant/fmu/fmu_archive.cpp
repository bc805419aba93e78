/// @file fmu_archive.cpp
#include "plant/fmu/fmu_archive.hpp"

#include <zip.h>

#include <filesystem>
#include <fstream>

namespace resbed::fmu {

struct FmuArchive::Zip {
  zip_t* handle = nullptr;
  ~Zip() {
    if (handle != nullptr) zip_discard(handle);  // read-only: nothing to write back
  }
};

namespace {

/// A zip_file_t closed on every path.
struct ZipEntry {
  zip_file_t* file = nullptr;
  ~ZipEntry() {
    if (file != nullptr) zip_fclose(file);
  }
};

std::string zip_error_text(int code) {
  zip_error_t error;
  zip_error_init_with_code(&error, code);
  std::string text = zip_error_strerror(&error);
  zip_error_fini(&error);
  return text;
}

}  // namespace

FmuArchive::FmuArchive(const std::string& path) : zip_(std::make_unique<Zip>()), path_(path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw FmuError("no FMU file '" + path + "'");
  int code = 0;
  zip_->handle = zip_open(path.c_str(), ZIP_RDONLY, &code);
  if (zip_->handle == nullptr)
    throw FmuError("'" + path + "' is not an FMU: not a zip archive (" + zip_error_text(code) + ")");
}

FmuArchive::~FmuArchive() = default;

bool FmuArchive::has(const std::string& entry) const {
  return zip_name_locate(zip_->handle, entry.c_str(), 0) >= 0;
}

std::string FmuArchive::read(const std::string& entry, std::size_t max_bytes) const {
  zip_stat_t st;
  zip_stat_init(&st);
  if (zip_stat(zip_->handle, entry.c_str(), 0, &st) != 0) throw FmuError("'" + path_ + "' has no " + entry);
  if ((st.valid & ZIP_STAT_SIZE) == 0 || st.size > max_bytes)
    throw FmuError(entry + " of '" + path_ + "' is larger than " + std::to_string(max_bytes) + " bytes");
  ZipEntry f{zip_fopen(zip_->handle, entry.c_str(), 0)};
  if (f.file == nullptr) throw FmuError("cannot open " + entry + " of '" + path_ + "': " + zip_strerror(zip_->handle));
  std::string bytes(static_cast<std::size_t>(st.size), '\0');
  const zip_int64_t got = zip_fread(f.file, bytes.data(), bytes.size());
  if (got < 0 || static_cast<zip_uint64_t>(got) != st.size)
    throw FmuError("cannot read " + entry + " of '" + path_ + "': " + zip_file_strerror(f.file));
  return bytes;
}

void FmuArchive::extract_to(const std::string& folder) const {
  namespace fs = std::filesystem;
  fs::create_directories(folder);
  const zip_int64_t n = zip_get_num_entries(zip_->handle, 0);
  for (zip_int64_t i = 0; i < n; ++i) {
    const char* raw = zip_get_name(zip_->handle, static_cast<zip_uint64_t>(i), 0);
    if (raw == nullptr) throw FmuError("'" + path_ + "': entry " + std::to_string(i) + " has no name");
    const std::string name = raw;
    const fs::path rel = fs::path(name).lexically_normal();
    if (name.empty() || rel.is_absolute() || rel.begin() == rel.end() || *rel.begin() == "..")
      throw FmuError("'" + path_ + "': entry '" + name + "' leaves the FMU's folder");
    const fs::path target = fs::path(folder) / rel;
    if (name.back() == '/') {
      fs::create_directories(target);
      continue;
    }
    fs::create_directories(target.parent_path());
    const std::string bytes = read(name, std::size_t{1} << 30);
    std::ofstream out(target, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) throw FmuError("cannot write '" + target.string() + "'");
  }
}

}  // namespace resbed::fmu
