/// @file progress.hpp
/// Run progress on the launcher's terminal: sim time, percent and
/// real-time factor. On a TTY one line is redrawn at most 10 times a second;
/// otherwise a line is printed every 10 %.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace resbed {

class ProgressDisplay {
 public:
  ProgressDisplay(std::string label, uint32_t steps, double step_size, bool enabled);
  void update(uint32_t step);
  void finish(uint32_t completed);

 private:
  void draw(uint32_t step, bool final_line);
  std::string label_;
  uint32_t steps_;
  double step_size_;
  bool enabled_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_draw_;
  int last_decile_ = -1;
};

}  // namespace resbed
