#pragma once
// A one-line progress bar on stderr for long work: done/total, rate and a free-form suffix.
// On a terminal it redraws in place; otherwise it prints a line at most every few seconds so
// that CI logs stay short.

#include <string>

namespace pursuit::core {

class ProgressBar {
 public:
  ProgressBar(std::string label, long total);
  // Redraws (rate-limited) with `done` units finished and `suffix` appended.
  void Update(long done, const std::string& suffix);
  // Final line, always printed.
  void Finish(const std::string& suffix);

 private:
  std::string Render(long done, const std::string& suffix) const;
  std::string label_;
  long total_;
  bool tty_;
  double last_draw_ = -1e9;
};

}  // namespace pursuit::core
