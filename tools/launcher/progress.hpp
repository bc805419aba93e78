/// @file progress.hpp
/// Run progress on the launcher's terminal: sim time, percent and
/// real-time factor, and in real-time mode the deadline misses so far (as
/// the plant last reported them). On a TTY one line is redrawn at most 10
/// times a second; otherwise a line is printed every 10 %.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace resbed {

class ProgressDisplay {
 public:
  /// `show_deadline_misses`: a paced run (--realtime), whose line also says
  /// how many steps missed their deadline.
  ProgressDisplay(std::string label, uint32_t steps, double step_size, bool enabled, bool show_deadline_misses);
  void update(uint32_t step, uint32_t deadline_misses);
  void finish(uint32_t completed, uint32_t deadline_misses);

 private:
  void draw(uint32_t step, bool final_line);
  std::string label_;
  uint32_t steps_;
  double step_size_;
  bool enabled_;
  bool show_deadline_misses_;
  uint32_t deadline_misses_ = 0;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_draw_;
  int last_decile_ = -1;
};

}  // namespace resbed
