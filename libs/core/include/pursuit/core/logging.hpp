#pragma once
// Logging goes only through spdlog loggers made here, so every process formats alike.

#include <spdlog/spdlog.h>

#include <memory>
#include <string>

namespace pursuit::core {

// Configures the default sink (stderr, "[time] [level] [name] msg") and level once per process.
// `level` is one of trace, debug, info, warn, error, off.
void SetupLogging(const std::string& level);

// A named logger sharing the process's sinks; created on first use.
std::shared_ptr<spdlog::logger> Logger(const std::string& name);

}  // namespace pursuit::core
