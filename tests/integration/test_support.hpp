#pragma once
// Helpers for tests that run Pursuit's real binaries: run a command and capture its output and
// exit code, and read text and JSON files.

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace pursuit::testing {

inline std::string Bin(const std::string& name) { return std::string(PURSUIT_BIN_DIR) + "/" + name; }
inline std::string SourceDir() { return PURSUIT_SOURCE_DIR; }

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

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
