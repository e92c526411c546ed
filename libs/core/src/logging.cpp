#include "pursuit/core/logging.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

#include <mutex>

#include "pursuit/core/errors.hpp"

namespace pursuit::core {

void SetupLogging(const std::string& level) {
  const auto lvl = spdlog::level::from_str(level);
  if (lvl == spdlog::level::off && level != "off") {
    throw UsageError("--log-level " + level +
                     ": unknown level; accepted: trace, debug, info, warn, error, off");
  }
  spdlog::set_level(lvl);
  spdlog::set_pattern("[%H:%M:%S.%e] [%^%l%$] [%n] %v");
}

std::shared_ptr<spdlog::logger> Logger(const std::string& name) {
  // Threads may ask for a new name at once (Fast DDS calls the discovery listener from each of
  // its receive threads), and spdlog refuses to register a name twice.
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  auto logger = spdlog::get(name);
  if (!logger) {
    logger = spdlog::stderr_color_mt(name);
    logger->set_level(spdlog::get_level());
  }
  return logger;
}

}  // namespace pursuit::core
