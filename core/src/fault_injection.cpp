#include "resbed/fault_injection.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "resbed/errors.hpp"
#include "resbed/transport.hpp"

namespace resbed {

void play_authentication_stall(const std::string& process) {
  const char* armed = std::getenv("RESBED_TEST_AUTHENTICATION_STALL");
  if (armed == nullptr || *armed == '\0') return;
  const std::string value = armed;
  const std::size_t first = value.find(':');
  const std::size_t second = first == std::string::npos ? first : value.find(':', first + 1);
  if (second == std::string::npos || first == 0 || second == first + 1 || second + 1 == value.size())
    throw TransportError("RESBED_TEST_AUTHENTICATION_STALL='" + value + "': expected PROCESS:PEER:FLAG");
  if (value.substr(0, first) != process) return;
  const std::string peer = value.substr(first + 1, second - first - 1);
  const std::string flag = value.substr(second + 1);
  if (flag != "-") {
    // Once: the first process to create the flag plays the stall.
    const int fd = ::open(flag.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    if (fd < 0) {
      if (errno == EEXIST) return;
      throw TransportError("RESBED_TEST_AUTHENTICATION_STALL: " + flag + ": " + std::strerror(errno));
    }
    ::close(fd);
  }
  throw TransportError("fastdds: DDS Security " + std::string(kAuthenticationNeverCompleted) + peer +
                       "; participant '" + process +
                       "' timed out waiting for matches (played by RESBED_TEST_AUTHENTICATION_STALL)");
}

}  // namespace resbed
