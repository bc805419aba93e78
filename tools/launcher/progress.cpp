#include "progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace resbed {

ProgressDisplay::ProgressDisplay(std::string label, uint32_t steps, double step_size, bool enabled,
                                 bool show_deadline_misses)
    : label_(std::move(label)),
      steps_(steps),
      step_size_(step_size),
      enabled_(enabled),
      show_deadline_misses_(show_deadline_misses),
      tty_(::isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

void ProgressDisplay::update(uint32_t step, uint32_t deadline_misses) {
  if (!enabled_) return;
  deadline_misses_ = deadline_misses;
  const auto now = std::chrono::steady_clock::now();
  if (tty_) {
    if (now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    draw(step, false);
    return;
  }
  const int decile = steps_ > 1 ? static_cast<int>(10.0 * step / (steps_ - 1)) : 10;
  if (decile != last_decile_) {
    last_decile_ = decile;
    draw(step, true);
  }
}

void ProgressDisplay::finish(uint32_t completed, uint32_t deadline_misses) {
  if (!enabled_) return;
  deadline_misses_ = deadline_misses;
  if (tty_) {
    draw(completed > 0 ? completed - 1 : 0, true);
  }
}

void ProgressDisplay::draw(uint32_t step, bool final_line) {
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double sim = step * step_size_;
  const double total = steps_ > 0 ? (steps_ - 1) * step_size_ : 0.0;
  const double percent = steps_ > 1 ? 100.0 * step / (steps_ - 1) : 100.0;
  const double rtf = wall > 0 ? sim / wall : 0.0;
  constexpr int kWidth = 24;
  const int filled = static_cast<int>(kWidth * percent / 100.0);
  std::string bar(filled, '#');
  bar.resize(kWidth, '.');
  const std::string misses =
      show_deadline_misses_ ? "  " + std::to_string(deadline_misses_) + " deadline misses" : std::string();
  std::fprintf(stderr, "%s%s [%s] %5.1f%%  t = %.3f / %.3f s  RTF %.2fx%s%s", tty_ ? "\r" : "", label_.c_str(),
               bar.c_str(), percent, sim, total, rtf, misses.c_str(), final_line ? "\n" : "");
  std::fflush(stderr);
}

}  // namespace resbed
