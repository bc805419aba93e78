// Run and sweep directories: see run_directory.hpp.
#include "run_directory.hpp"

#include <fcntl.h>
#include <pwd.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>

#include "resbed/csv_trace.hpp"
#include "resbed/deployment_spec.hpp"
#include "resbed/output_file.hpp"
#include "resbed/spec/node.hpp"

namespace resbed {
namespace {

namespace fs = std::filesystem;

const char* kind_name(DirectoryKind kind) { return kind == DirectoryKind::kRun ? "run" : "sweep"; }

DirectoryKind other(DirectoryKind kind) { return kind == DirectoryKind::kRun ? DirectoryKind::kSweep : DirectoryKind::kRun; }

std::string quoted(const std::string& path) { return "'" + spec::printable(path, 1024) + "'"; }

/// The path with every existing component's symlinks resolved ("" if it cannot be).
std::string resolved(const std::string& path) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(path, ec);
  if (ec) return "";
  const fs::path canonical = fs::weakly_canonical(absolute, ec);
  return ec ? absolute.lexically_normal().string() : canonical.string();
}

/// The home directories of this machine's users (resolved), and $HOME.
std::set<std::string> home_directories() {
  std::set<std::string> homes;
  if (const char* home = std::getenv("HOME"); home != nullptr && home[0] == '/') homes.insert(resolved(home));
  ::setpwent();
  while (const passwd* entry = ::getpwent())
    if (entry->pw_dir != nullptr && entry->pw_dir[0] == '/') homes.insert(resolved(entry->pw_dir));
  ::endpwent();
  homes.erase("");
  return homes;
}

bool is_regular_marker(const std::string& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string marker_path(const std::string& dir, DirectoryKind kind) { return dir + "/" + marker_name(kind); }

std::string marker_header(DirectoryKind kind) {
  return std::string("resbed ") + kind_name(kind) +
         " directory: resbed may empty its traces/, stats/ and logs/; one writer at a time (docs/failure-modes.md)\n";
}

/// "2025-05-01 10:00:00 +0000", now.
std::string now_text() {
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  ::localtime_r(&now, &local);
  char text[64];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S %z", &local);
  return text;
}

/// "pid 4242, started ...: <command>" from a held marker's lines.
std::string holder_of(int fd) {
  std::string text(8192, '\0');
  const ssize_t n = ::pread(fd, text.data(), text.size(), 0);
  text.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
  std::string pid, started, command;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("pid: ", 0) == 0) pid = line.substr(5);
    if (line.rfind("started: ", 0) == 0) started = line.substr(9);
    if (line.rfind("command: ", 0) == 0) command = line.substr(9);
  }
  if (pid.empty()) return "its pid is not written yet";
  return "pid " + spec::printable(pid, 32) + (started.empty() ? "" : ", started " + spec::printable(started, 64)) +
         (command.empty() ? "" : ": " + spec::printable(command, 500));
}

}  // namespace

const char* marker_name(DirectoryKind kind) { return kind == DirectoryKind::kRun ? ".resbed-run" : ".resbed-sweep"; }

std::string directory_refusal(const std::string& path, DirectoryKind kind) {
  if (path.empty()) return "an empty path is no directory";
  const std::string real = resolved(path);
  if (real == "/") return quoted(path) + " is the root directory; resbed writes a " + kind_name(kind) +
                          " into a directory of its own (e.g. runs/NAME)";
  if (home_directories().count(real))
    return quoted(path) + " is a home directory; resbed writes a " + kind_name(kind) +
           " into a directory of its own (e.g. " + spec::printable(path, 1024) + "/runs/NAME)";
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::not_found) return "";
  if (ec) return quoted(path) + " cannot be examined: " + ec.message();
  if (status.type() != fs::file_type::directory) return quoted(path) + " exists and is not a directory";
  if (is_regular_marker(marker_path(path, kind))) return "";
  if (is_regular_marker(marker_path(path, other(kind))))
    return quoted(path) + " is a " + kind_name(other(kind)) + " directory, not a " + kind_name(kind) + " directory";
  fs::directory_iterator it(path, ec);
  if (ec) return quoted(path) + " cannot be read: " + ec.message();
  if (it == fs::directory_iterator()) return "";
  return quoted(path) + " is not empty and is not a resbed " + kind_name(kind) + " directory (it has no " +
         marker_name(kind) + "); resbed writes only into a new or empty directory, or one it made, so that it never " +
         "deletes what it did not write: choose another directory (or, if an older resbed made this one, mark it: " +
         "touch " + spec::printable(path, 1024) + "/" + marker_name(kind) + ")";
}

void mark_run_directory(const std::string& path, DirectoryKind kind) {
  if (const std::string why = directory_refusal(path, kind); !why.empty()) throw DirectoryRefused(why);
  make_directories(path);
  const std::string marker = marker_path(path, kind);
  const int fd = ::open(marker.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) {
    if (errno == EEXIST && is_regular_marker(marker)) return;  // marked already (or by a rival just now)
    throw OutputError(marker + ": cannot create: " + std::strerror(errno));
  }
  // The marker is its existence; a header that cannot be written (a full
  // disk) leaves it valid.
  const std::string header = marker_header(kind);
  (void)!::write(fd, header.data(), header.size());
  ::close(fd);
}

RunDirectoryLock::RunDirectoryLock(RunDirectoryLock&& other) noexcept
    : fd_(other.fd_), path_(std::move(other.path_)), kind_(other.kind_) {
  other.fd_ = -1;
}

RunDirectoryLock::~RunDirectoryLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

void RunDirectoryLock::empty_previous_run() const {
  if (kind_ != DirectoryKind::kRun || fd_ < 0)
    throw std::logic_error("empty_previous_run: not the held lock of a run directory");
  std::error_code ec;
  // security/: the previous run's keys and documents (a secured run makes new ones).
  // rogue/: the previous run's outsiders' ground truth and foreign identities.
  // attempts/: the outputs of the previous run's attempts that were started again.
  for (const char* sub : {"traces", "stats", "logs", "security", "rogue", "attempts"}) {
    fs::remove_all(path_ + "/" + sub, ec);
    if (ec) throw OutputError(path_ + "/" + sub + ": cannot remove the previous run's files: " + ec.message());
  }
  for (const char* file : {"summary.json", "summary.json.tmp"}) {
    fs::remove(path_ + "/" + file, ec);
    if (ec) throw OutputError(path_ + "/" + file + ": cannot remove the previous run's file: " + ec.message());
  }
  for (const char* sub : {"traces", "stats", "logs"}) make_directories(path_ + "/" + sub);
}

void RunDirectoryLock::set_aside_attempt(const std::string& attempt_dir) const {
  if (kind_ != DirectoryKind::kRun || fd_ < 0)
    throw std::logic_error("set_aside_attempt: not the held lock of a run directory");
  const std::string kept = path_ + "/" + attempt_dir;
  std::error_code ec;
  if (fs::exists(kept, ec)) throw OutputError(kept + ": exists already: an attempt's outputs would be mixed");
  make_directories(kept);
  for (const char* sub : {"traces", "stats", "logs", "rogue"}) {
    const std::string from = path_ + "/" + sub;
    if (!fs::exists(from, ec)) continue;
    fs::rename(from, kept + "/" + sub, ec);
    if (ec) throw OutputError(from + ": cannot move it to " + kept + ": " + ec.message());
  }
  for (const char* sub : {"traces", "stats", "logs"}) make_directories(path_ + "/" + sub);
}

RunDirectoryLock claim_run_directory(const std::string& path, const std::string& command_line, DirectoryKind kind) {
  mark_run_directory(path, kind);
  const std::string marker = marker_path(path, kind);
  const int fd = ::open(marker.c_str(), O_RDWR | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) throw OutputError(marker + ": cannot open: " + std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    std::string holder = err == EWOULDBLOCK ? holder_of(fd) : std::string();
    ::close(fd);
    if (err != EWOULDBLOCK) throw OutputError(marker + ": cannot lock: " + std::strerror(err));
    throw DirectoryInUse(quoted(path) + " is being written by another resbed (" + holder +
                         "); an output directory has one writer at a time: wait until it ends, or choose another one");
  }
  // Who holds it, for a rival's message. The lock holds without it (a full
  // disk): only that message then lacks the holder.
  const std::string text = marker_header(kind) + "pid: " + std::to_string(::getpid()) + "\nstarted: " + now_text() +
                           "\ncommand: " + command_line + "\n";
  if (::ftruncate(fd, 0) == 0) (void)!::pwrite(fd, text.data(), text.size(), 0);
  return RunDirectoryLock(fd, path, kind);
}

std::string remote_run_directory_script(const std::string& dir, const std::string& then) {
  const std::string d = shell_word(dir);
  const std::string refuse = "{ echo \"resbed: out_dir $d ";
  const std::string code = "\" >&2; exit " + std::to_string(kRemoteRefusedExit) + "; }";
  std::ostringstream s;
  s << "d=" << d << "; "
    << "if [ -e \"$d\" ] || [ -L \"$d\" ]; then "
    << "[ -d \"$d\" ] || " << refuse << "exists and is not a directory" << code << "; "
    << "r=$(cd \"$d\" && pwd -P) || " << refuse << "cannot be entered" << code << "; "
    << "[ \"$r\" != / ] || " << refuse << "is the root directory; give the host a directory of its own" << code << "; "
    << "h=$(cd 2>/dev/null && pwd -P); "
    << "[ -z \"$h\" ] || [ \"$r\" != \"$h\" ] || " << refuse
    << "is the home directory; give the host a directory of its own" << code << "; "
    << "[ -f \"$d/.resbed-run\" ] || [ -z \"$(ls -A \"$d\")\" ] || " << refuse
    << "is not empty and is not a resbed run directory (it has no .resbed-run); resbed writes only into a new or "
       "empty directory, or one it made: choose another out_dir"
    << code << "; fi; "
    << "mkdir -p \"$d\" && { [ -f \"$d/.resbed-run\" ] || echo 'resbed run directory (docs/hosts.md)' > "
       "\"$d/.resbed-run\"; } && "
    << "rm -rf \"$d/logs\" \"$d/traces\" \"$d/stats\" && mkdir -p \"$d/logs\" \"$d/traces\" \"$d/stats\" && " << then;
  return s.str();
}

}  // namespace resbed
