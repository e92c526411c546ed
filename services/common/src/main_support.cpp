#include "pursuit/services/main_support.hpp"

#include <malloc.h>
#include <pthread.h>
#include <sys/prctl.h>
#include <unistd.h>
#include <signal.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <set>

#include "pursuit/core/errors.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/services/handshake_recovery.hpp"
#include "pursuit/transport/dds_profile.hpp"
#include "pursuit/transport/shm_cleanup.hpp"

namespace pursuit::services {

void AddCommonFlags(CLI::App& app, CommonFlags& flags) {
  if (const char* env = std::getenv("PURSUIT_DOMAIN")) flags.domain = std::atoi(env);
  app.add_option("--domain", flags.domain, "DDS domain id (default: $PURSUIT_DOMAIN or 0)")
      ->check(CLI::Range(0, 232));
  app.add_option("--log-level", flags.log_level, "trace, debug, info, warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
  app.add_option("--id", flags.id, "service id on the domain (default: <kind>-<host>-<pid>)");
  flags.dds_profile = transport::DdsProfileFromEnvironment();
  const CLI::Validator resolvable(
      [](std::string& choice) -> std::string {
        try {
          // Files are checked when the participant, whose name picks its identity, is made.
          transport::ResolveDdsProfile(choice, transport::ProfileVariables("pursuit"),
                                       /*check_files=*/false);
          return "";
        } catch (const core::UsageError& e) {
          return e.what();
        }
      },
      "PROFILE");
  app.add_option("--dds-profile", flags.dds_profile,
                 "Fast DDS profile: " +
                     core::JoinNames(transport::BuiltinDdsProfileNames()) +
                     " (deploy/dds/<name>.xml) or an XML file; default: $PURSUIT_DDS_PROFILE or " +
                     transport::kDefaultDdsProfile)
      ->check(resolvable)
      ->each([](const std::string& choice) { ::setenv(transport::kDdsProfileEnv, choice.c_str(), 1); });
}

void HandleStopSignals(std::function<void()> on_signal) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread([set, cb = std::move(on_signal)]() mutable {
    int sig = 0;
    int received = 0;
    while (sigwait(&set, &sig) == 0) {
      if (++received == 1) {
        cb();
        continue;
      }
      // A second signal means "now": no orderly stop. Every file Pursuit writes is replaced
      // atomically, so what is on disk stays whole; the services this process started end with
      // it (PR_SET_PDEATHSIG, EndWithParent below).
      static const char kNow[] = "\nsecond signal: stopping now\n";
      [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, kNow, sizeof(kNow) - 1);
      std::_Exit(130);
    }
  }).detach();
}

int GuardedMain(const std::string& program, const std::function<int()>& body) {
  // Blocks of 1 MiB and more are mapped on their own and given back to the system when freed.
  // glibc's default raises that threshold after each such block is freed, and then serves the
  // next large samples from the heap, which it keeps: a peer that sent oversize batches left
  // perception at 1.8 GiB where with a fixed threshold it stays at 0.1 GiB (hostile-peer test).
  constexpr int kMapBlocksFromBytes = 1 << 20;
  ::mallopt(M_MMAP_THRESHOLD, kMapBlocksFromBytes);
  try {
    return body();
  } catch (const core::UsageError& e) {
    std::fprintf(stderr, "%s: error: %s\n", program.c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", program.c_str(), e.what());
    return 1;
  }
}

void CleanStaleSharedMemoryAtStart() {
  const transport::ShmCleanup cleaned = transport::CleanStaleSharedMemory();
  if (cleaned.zombies > 0) {
    core::Logger("shm")->info(
        "removed {} shared-memory segment(s) and port(s) of Fast DDS left by killed processes "
        "({} files in /dev/shm)",
        cleaned.zombies, cleaned.removed.size());
  }
}

namespace {
// A service started by `pursuit train`/`eval` (which set PURSUIT_PARENT_PID) stops when that
// process dies, even by SIGKILL, instead of lingering on the domain as an orphan.
void EndWithParent() {
  const char* parent = std::getenv("PURSUIT_PARENT_PID");
  if (parent == nullptr) return;
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (::getppid() != static_cast<pid_t>(std::atoi(parent))) std::raise(SIGTERM);  // already gone
}
}  // namespace

int RunServiceMain(const std::string& program, const CommonFlags& flags,
                   const std::function<std::unique_ptr<Service>(transport::Participant&)>& make) {
  return GuardedMain(program, [&] {
    core::SetupLogging(flags.log_level);
    EndWithParent();
    std::atomic<Service*> running{nullptr};
    std::atomic<bool> stop_early{false};
    HandleStopSignals([&] {
      stop_early = true;
      if (Service* s = running.load()) s->Stop();
    });
    CleanStaleSharedMemoryAtStart();
    transport::ParticipantOptions participant_options;
    participant_options.domain_id = flags.domain;
    participant_options.name = program;
    participant_options.dds_profile = flags.dds_profile;
    std::set<std::string> mended_peers;  // GUIDs of the peers a stall was mended for
    for (;;) {
      transport::Participant participant(participant_options);
      std::unique_ptr<Service> service = make(participant);
      bool recreate = false;
      {
        running = service.get();
        if (stop_early) service->Stop();
        HandshakeWatchdog watchdog(program, participant, *service, mended_peers);
        service->Run();
        service->Stop();  // ends the watchdog when Run() returned on its own
        running = nullptr;
        recreate = watchdog.Recreate();
      }
      if (!recreate || stop_early) return 0;
    }
  });
}

}  // namespace pursuit::services
