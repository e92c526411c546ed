#pragma once
// Error types shared by every library. Startup and configuration failures throw; the service
// mains turn them into one message and a non-zero exit code (see services/common/main_support).

#include <stdexcept>
#include <string>
#include <vector>

namespace pursuit::core {

// Bad input from a user: a file, key or value that is not accepted. what() names the place and
// the accepted values.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Several configuration problems found at once, so the user fixes them in one go.
class ConfigError : public UsageError {
 public:
  explicit ConfigError(std::vector<std::string> problems)
      : UsageError(Join(problems)), problems_(std::move(problems)) {}
  const std::vector<std::string>& Problems() const { return problems_; }

 private:
  static std::string Join(const std::vector<std::string>& problems) {
    std::string out;
    for (const auto& p : problems) {
      if (!out.empty()) out += "\n";
      out += p;
    }
    return out;
  }
  std::vector<std::string> problems_;
};

// Joins names for "accepted values are: a, b, c" messages.
inline std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

}  // namespace pursuit::core
