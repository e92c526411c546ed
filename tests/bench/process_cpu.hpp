#pragma once
// CPU time of processes, from /proc/<pid>/stat, for the benchmarks' "CPU per step" figures.

#include <unistd.h>

#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "pursuit/services/child_process.hpp"

namespace pursuit::bench {

// User + system CPU seconds a process has used so far, 0 if unreadable.
inline double CpuSeconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');  // the command name may hold spaces
  if (close == std::string::npos) return 0.0;
  std::istringstream fields(text.substr(close + 2));
  std::string field;
  double ticks = 0.0;
  for (int i = 3; fields >> field; ++i) {
    if (i == 14 || i == 15) ticks += std::stod(field);  // utime, stime
    if (i == 15) break;
  }
  return ticks / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

inline double CpuSeconds(const std::vector<services::ChildProcess>& children) {
  double total = 0.0;
  for (const auto& c : children) total += CpuSeconds(c.Pid());
  return total;
}

}  // namespace pursuit::bench
