/// @file report_command.hpp
/// `resbed report RUN_DIR... [--out DIR] [--labels a,b] [--title T] [--json]`:
/// figures and tables of run directories. The work is done by tools/report.py
/// (matplotlib); this command finds the script and replaces the launcher with
/// `/usr/bin/python3 report.py ARGS...` (execv, no shell), so the script's
/// exit code is the command's (docs/report.md).
#pragma once

#include <string>
#include <vector>

namespace resbed {

struct ReportOptions {
  std::vector<std::string> args;  ///< passed to report.py unchanged
  std::string bin_dir;            ///< the launcher's directory
};

/// Where report.py is looked for, in order: $RESBED_TOOLS_DIR/report.py (an
/// explicit choice; an error if it is set but holds no report.py), next to the
/// launcher (BIN/report.py, BIN/../share/resbed/tools/report.py), then the
/// source tree the launcher was built from (compile definition
/// RESBED_TOOLS_DIR). Empty if none exists; `error` says why.
std::string locate_report_script(const std::string& bin_dir, std::string& error);

/// Does not return on success (execv). Returns 2 if report.py or
/// /usr/bin/python3 cannot be found or executed.
int report_runs(const ReportOptions& options);

}  // namespace resbed
