/// @file warning_log.cpp
#include "resbed/warning_log.hpp"

namespace resbed {

int WarningLog::print(const std::vector<ScenarioWarning>& warnings, std::ostream& out, const std::string& prefix) {
  int written = 0;
  for (const ScenarioWarning& w : warnings) {
    if (!printed_.insert({w.file, w.line}).second) continue;
    out << prefix << "warning: " << w.text() << "\n";
    ++written;
  }
  out.flush();
  return written;
}

WarningLog& warning_log() {
  static WarningLog log;
  return log;
}

}  // namespace resbed
