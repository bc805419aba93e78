#include "domain_claim.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <optional>

namespace resbed {

namespace {

constexpr int kMaxDomain = 232;

/// The folder of the lock files, created private (0700) if needed; it must
/// be a directory of ours, not a link.
std::string lock_folder() {
  std::string dir;
  if (const char* xdg = std::getenv("XDG_RUNTIME_DIR"); xdg && *xdg && xdg[0] == '/')
    dir = std::string(xdg) + "/resbed";
  else
    dir = "/tmp/resbed-" + std::to_string(::getuid());
  if (::mkdir(dir.c_str(), 0700) != 0 && errno != EEXIST)
    throw Error("cannot claim a DDS domain: cannot create " + dir + ": " + std::strerror(errno));
  struct stat st {};
  if (::lstat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode) || st.st_uid != ::getuid())
    throw Error("cannot claim a DDS domain: " + dir + " is not a directory owned by this user");
  return dir;
}

/// The inode of this process' network namespace ("4026531840"), or "0".
std::string network_namespace() {
  char target[64] = {};
  const ssize_t n = ::readlink("/proc/self/ns/net", target, sizeof target - 1);
  if (n <= 0) return "0";
  std::string t(target, static_cast<std::size_t>(n));  // "net:[4026531840]"
  const auto open = t.find('['), close = t.find(']');
  return open != std::string::npos && close != std::string::npos ? t.substr(open + 1, close - open - 1) : "0";
}

/// The pid written in a held lock file (0 if unreadable).
long holder_of(int fd) {
  char text[32] = {};
  const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
  return n > 0 ? std::strtol(text, nullptr, 10) : 0;
}

}  // namespace

DomainClaim DomainClaim::claim(int requested, int highest, int span) {
  highest = std::clamp(highest, 1, kMaxDomain);
  const std::string dir = lock_folder();
  const std::string netns = network_namespace();
  auto path_of = [&](int id) { return dir + "/domain-" + std::to_string(id) + ".net-" + netns + ".lock"; };
  auto try_claim = [&](int id, long& holder) -> int {
    const std::string path = path_of(id);
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0600);
    if (fd < 0) throw Error("cannot claim DDS domain " + std::to_string(id) + ": " + path + ": " + std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      holder = holder_of(fd);
      ::close(fd);
      return -1;
    }
    const std::string pid = std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
      // The lock holds without the pid; only the message of a rival loses it.
    }
    return fd;
  };
  // The domains above `id` whose ports the run's reach too, held as well;
  // nullopt (none kept) if one is taken: `busy` and `holder` name it.
  auto claim_span = [&](int id, long& holder, int& busy) -> std::optional<std::vector<int>> {
    std::vector<int> fds;
    for (int k = 1; k < span; ++k) {
      const int fd = try_claim(id + k, holder);
      if (fd < 0) {
        busy = id + k;
        for (int held : fds) ::close(held);
        return std::nullopt;
      }
      fds.push_back(fd);
    }
    return fds;
  };
  span = std::clamp(span, 1, kMaxDomain + 1);
  if (requested >= 0) {
    if (requested + span - 1 > kMaxDomain)
      throw Error("domain " + std::to_string(requested) + ": the run's ports reach " + std::to_string(span - 1) +
                  " domain(s) beyond it, past " + std::to_string(kMaxDomain));
    long holder = 0;
    int busy = requested;
    const int fd = try_claim(requested, holder);
    std::optional<std::vector<int>> spanned;
    if (fd >= 0) {
      spanned = claim_span(requested, holder, busy);
      if (!spanned) ::close(fd);
    }
    if (!spanned)
      throw DomainInUse("domain " + std::to_string(busy) + " is in use by another resbed run" +
                        (holder > 0 ? " (pid " + std::to_string(holder) + ")" : std::string()) +
                        (busy != requested ? " (this run's ports reach into it from domain " +
                                                 std::to_string(requested) + ")"
                                           : std::string()) +
                        "; choose another --domain, or leave it out to take a free one");
    return DomainClaim(requested, fd, path_of(requested), std::move(*spanned));
  }
  const int first = 1 + static_cast<int>(::getpid() % highest);
  for (int i = 0; i < highest; ++i) {
    const int id = (first - 1 + i) % highest + 1;  // 1..highest, starting at `first`
    if (id + span - 1 > kMaxDomain) continue;
    long holder = 0;
    int busy = 0;
    if (const int fd = try_claim(id, holder); fd >= 0) {
      if (auto spanned = claim_span(id, holder, busy)) return DomainClaim(id, fd, path_of(id), std::move(*spanned));
      ::close(fd);
    }
  }
  throw Error("no free DDS domain: every id 1.." + std::to_string(highest) + " is held by another resbed run (" +
              dir + ")");
}

DomainClaim::DomainClaim(DomainClaim&& other) noexcept
    : id_(other.id_), fd_(other.fd_), path_(std::move(other.path_)), spanned_fds_(std::move(other.spanned_fds_)) {
  other.fd_ = -1;
  other.spanned_fds_.clear();
}

DomainClaim::~DomainClaim() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock; the file stays for the next run
  for (int fd : spanned_fds_) ::close(fd);
}

}  // namespace resbed
