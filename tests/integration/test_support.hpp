#pragma once
// Helpers for tests that run Pursuit's real binaries: run a command and capture its output and
// exit code, read text and JSON files, and wait for something to happen.

#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace pursuit::testing {

inline std::string Bin(const std::string& name) { return std::string(PURSUIT_BIN_DIR) + "/" + name; }
inline std::string SourceDir() { return PURSUIT_SOURCE_DIR; }

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// `argv` as one shell command line, each argument single-quoted (none may hold a quote).
inline std::string ShellCommand(const std::vector<std::string>& argv) {
  std::string out;
  for (const auto& a : argv) out += "'" + a + "' ";
  return out;
}

inline CommandResult RunCommand(const std::string& command) {
  CommandResult r;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return r;
  char buf[4096];
  size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof(buf), pipe)) > 0) r.output.append(buf, n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// Polls `pred` every 20 ms until it holds (true) or `seconds` pass (false). Give generous
// limits: they only bound a failure, and under the sanitizers beside other tests discovery and
// start-up can take seconds.
template <typename Pred>
bool WaitUntil(Pred pred, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!pred()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

// `pursuit status --domain <domain> <flags> --wait 1.5`, asked again until `accept(output)` or
// `seconds` pass; the last answer. Services just started must first be discovered by the fresh
// participant of each query, which then hears their heartbeats (every 0.25 s).
template <typename Accept>
CommandResult StatusUntil(const std::string& domain, const std::string& flags, Accept accept,
                          double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (;;) {
    auto r = RunCommand(Bin("pursuit") + " status --domain " + domain + " " + flags +
                        " --wait 1.5");
    if (accept(r.output) || std::chrono::steady_clock::now() > until) return r;
  }
}

// Seconds from `start` to the first line of `train_log` that holds `marker` (-1: none).
inline double DetectedAfter(const std::string& train_log, std::chrono::system_clock::time_point start,
                            const std::string& marker = " is gone; ") {
  std::ifstream in(train_log);
  for (std::string line; std::getline(in, line);) {
    if (line.find(marker) == std::string::npos) continue;
    // "[hh:mm:ss.mmm] ..." in local time, like `start` (when the fault was made) below.
    int h = 0, m = 0, sec = 0, ms = 0;
    if (std::sscanf(line.c_str(), "[%d:%d:%d.%d]", &h, &m, &sec, &ms) != 4) continue;
    const std::time_t t = std::chrono::system_clock::to_time_t(start);
    std::tm local{};
    ::localtime_r(&t, &local);
    const double start_s = local.tm_hour * 3600.0 + local.tm_min * 60.0 + local.tm_sec +
                           static_cast<double>(std::chrono::duration_cast<std::chrono::milliseconds>(
                                                   start.time_since_epoch())
                                                   .count() %
                                               1000) /
                               1000.0;
    return h * 3600.0 + m * 60.0 + sec + ms / 1000.0 - start_s;
  }
  return -1.0;
}

inline nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

// The whole file, byte for byte ("" when it cannot be read).
inline std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every .log file in `dir` under a header naming it, for a failure message that shows where a
// run of real services stalled.
inline std::string ServiceLogs(const std::string& dir) {
  std::string all;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (entry.path().extension() != ".log") continue;
    all += "== " + entry.path().string() + "\n" + ReadText(entry.path().string());
  }
  return all;
}

inline std::string FreshDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("pursuit-test-" + name);
  std::filesystem::remove_all(dir);
  return dir.string();
}

inline std::string WriteFile(const std::string& path, const std::string& content) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream(path) << content;
  return path;
}

}  // namespace pursuit::testing
