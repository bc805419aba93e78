/// @file output_file.cpp
/// Checked and atomic output files (output_file.hpp).
#include "resbed/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace resbed {

std::string output_failure(const std::string& path, const std::string& what, int err) {
  return path + ": " + what + " failed: " + std::strerror(err);
}

namespace {

/// Writes all of `text` at offset 0 of `fd`; returns 0 or the errno.
int write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::pwrite(fd, text.data() + done, text.size() - done, static_cast<off_t>(done));
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (n == 0) return EIO;
    done += static_cast<std::size_t>(n);
  }
  return 0;
}

}  // namespace

void write_file(const std::string& path, const std::string& text) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw OutputError(path + ": cannot create: " + std::strerror(errno));
  if (const int err = write_all(fd, text); err != 0) {
    ::close(fd);
    throw OutputError(output_failure(path, "write", err));
  }
  if (::close(fd) != 0) throw OutputError(output_failure(path, "close", errno));
}

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  // A reservation (reserve_file) is reused: written from offset 0, then cut to size.
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw OutputError(path + ": cannot create " + tmp + ": " + std::strerror(errno));
  auto fail = [&](const std::string& what, int err) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw OutputError(output_failure(path, what, err));
  };
  if (const int err = write_all(fd, text); err != 0) fail("write", err);
  if (::ftruncate(fd, static_cast<off_t>(text.size())) != 0) fail("write", errno);
  if (::fsync(fd) != 0) fail("sync", errno);
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw OutputError(output_failure(path, "close", err));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw OutputError(output_failure(path, "rename", err));
  }
}

void reserve_file(const std::string& path, std::size_t bytes) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return;
  (void)::posix_fallocate(fd, 0, static_cast<off_t>(bytes));
  ::close(fd);
}

FileReservation::FileReservation(std::string path, std::size_t bytes) : path_(std::move(path)) {
  reserve_file(path_, bytes);
}

FileReservation::~FileReservation() {
  // After write_file_atomically() the temporary file is renamed: nothing to remove.
  (void)::unlink((path_ + ".tmp").c_str());
}

}  // namespace resbed
