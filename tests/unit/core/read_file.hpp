#pragma once
// The whole of a file, as bytes, for the core tests that check what was written.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace pursuit::core::testing {

inline std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace pursuit::core::testing
