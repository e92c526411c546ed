#pragma once
// What every main() shares: common flags, logging, SIGINT/SIGTERM handling, and turning
// exceptions into one clear message and an exit code (2: bad input, 1: runtime failure).

#include <CLI/CLI.hpp>

#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "pursuit/services/service.hpp"
#include "pursuit/transport/participant.hpp"

namespace pursuit::services {

struct CommonFlags {
  int domain = 0;  // default: $PURSUIT_DOMAIN or 0
  std::string log_level = "info";
  std::string id;  // service id; default derived from kind, host and pid
  // Fast DDS profile, a built-in name or an XML file (transport/dds_profile.hpp). Given, it is
  // also exported as PURSUIT_DDS_PROFILE, so that the services a command starts share it.
  std::string dds_profile;  // default: $PURSUIT_DDS_PROFILE or "local"
};

void AddCommonFlags(CLI::App& app, CommonFlags& flags);

// Blocks SIGINT and SIGTERM in every thread and starts a thread that runs `on_signal` when the
// first arrives; a second one ends the process at once with status 130. Call before any other
// thread (DDS included) is created.
void HandleStopSignals(std::function<void()> on_signal);

// Runs `body`, mapping core::UsageError to exit code 2 and other exceptions to 1, each printed
// as "<program>: error: <what>".
int GuardedMain(const std::string& program, const std::function<int()>& body);

// Removes Fast DDS shared-memory files that killed processes left in /dev/shm (see
// transport/shm_cleanup.hpp), logging how many. Every service and `pursuit train`/`eval` call it
// before they create their participant.
void CleanStaleSharedMemoryAtStart();

// The whole life of a service process: participant, service, signals, Run().
int RunServiceMain(const std::string& program, const CommonFlags& flags,
                   const std::function<std::unique_ptr<Service>(transport::Participant&)>& make);

}  // namespace pursuit::services
