// `resbed report`: see report_command.hpp.
#include "report_command.hpp"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace resbed {

namespace {

constexpr const char* kPython = "/usr/bin/python3";

bool is_file(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::is_regular_file(p, ec);
}

}  // namespace

std::string locate_report_script(const std::string& bin_dir, std::string& error) {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("RESBED_TOOLS_DIR"); env && *env) {
    const fs::path p = fs::path(env) / "report.py";
    if (is_file(p)) return p.string();
    error = "RESBED_TOOLS_DIR=" + std::string(env) + " holds no report.py";
    return {};
  }
  std::vector<fs::path> candidates = {fs::path(bin_dir) / "report.py",
                                      fs::path(bin_dir) / ".." / "share" / "resbed" / "tools" / "report.py"};
#ifdef RESBED_TOOLS_DIR
  candidates.push_back(fs::path(RESBED_TOOLS_DIR) / "report.py");
#endif
  for (const fs::path& p : candidates)
    if (is_file(p)) return fs::weakly_canonical(p).string();
  error = "tools/report.py not found (looked next to " + bin_dir +
#ifdef RESBED_TOOLS_DIR
          " and in " RESBED_TOOLS_DIR
#endif
          "); set RESBED_TOOLS_DIR to the directory holding report.py";
  return {};
}

int report_runs(const ReportOptions& options) {
  std::string error;
  const std::string script = locate_report_script(options.bin_dir, error);
  if (script.empty()) {
    std::fprintf(stderr, "resbed report: %s\n", error.c_str());
    return 2;
  }
  if (::access(kPython, X_OK) != 0) {
    std::fprintf(stderr,
                 "resbed report: %s not found; the report needs Debian's python3 with python3-numpy and "
                 "python3-matplotlib (apt-get install python3-matplotlib)\n",
                 kPython);
    return 2;
  }
  std::vector<std::string> args = {kPython, script};
  args.insert(args.end(), options.args.begin(), options.args.end());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  // The launcher blocks the termination signals for its watcher thread
  // (resbed/signals.hpp); the mask survives execv, so restore it for Python.
  sigset_t none;
  sigemptyset(&none);
  pthread_sigmask(SIG_SETMASK, &none, nullptr);
  std::fflush(nullptr);
  ::execv(kPython, argv.data());
  std::fprintf(stderr, "resbed report: cannot execute %s: %s\n", kPython, std::strerror(errno));
  return 2;
}

}  // namespace resbed
