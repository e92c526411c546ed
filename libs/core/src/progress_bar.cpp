#include "pursuit/core/progress_bar.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include "pursuit/core/clock.hpp"

namespace pursuit::core {

ProgressBar::ProgressBar(std::string label, long total)
    : label_(std::move(label)), total_(std::max(1L, total)), tty_(::isatty(STDERR_FILENO) != 0) {}

std::string ProgressBar::Render(long done, const std::string& suffix) const {
  constexpr int kWidth = 30;
  const double frac = std::clamp(static_cast<double>(done) / static_cast<double>(total_), 0.0, 1.0);
  const int filled = static_cast<int>(frac * kWidth);
  std::string bar = label_ + " [" + std::string(filled, '#') + std::string(kWidth - filled, '.') +
                    "] " + std::to_string(done) + "/" + std::to_string(total_);
  if (!suffix.empty()) bar += "  " + suffix;
  return bar;
}

void ProgressBar::Update(long done, const std::string& suffix) {
  const double now = MonotonicSeconds();
  const double min_interval = tty_ ? 0.1 : 5.0;
  if (now - last_draw_ < min_interval) return;
  last_draw_ = now;
  const std::string line = Render(done, suffix);
  if (tty_) {
    std::fprintf(stderr, "\r%s\033[K", line.c_str());
  } else {
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  std::fflush(stderr);
}

void ProgressBar::Finish(const std::string& suffix) {
  const std::string line = Render(total_, suffix);
  std::fprintf(stderr, tty_ ? "\r%s\033[K\n" : "%s\n", line.c_str());
  std::fflush(stderr);
}

}  // namespace pursuit::core
