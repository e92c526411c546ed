#include <cstdio>
#include <iomanip>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/services/status_board.hpp"

namespace pursuit::cli {

void AddStatusOptions(CLI::App& cmd, StatusArgs& args) {
  cmd.add_flag("--json", args.json, "print JSON");
  cmd.add_option("--wait", args.wait_s, "seconds to listen for heartbeats")
      ->check(CLI::Range(0.1, 60.0));
  services::AddCommonFlags(cmd, args.flags);
}

int RunStatus(const StatusArgs& args) {
  return services::GuardedMain("pursuit status", [&] {
    core::SetupLogging(args.flags.log_level);
    transport::Participant participant({args.flags.domain, "pursuit-status"});
    services::PeerDirectory peers(participant);
    std::this_thread::sleep_for(std::chrono::duration<double>(args.wait_s));
    const auto all = peers.All();
    if (args.json) {
      nlohmann::json out = nlohmann::json::array();
      for (const auto& p : all) {
        nlohmann::json counters = nlohmann::json::object();
        for (const auto& c : p.status.counters()) counters[c.name()] = c.value();
        out.push_back({{"service_id", p.status.service_id()},
                       {"kind", p.status.kind()},
                       {"host", p.status.host()},
                       {"pid", p.status.pid()},
                       {"slots", p.status.slots()},
                       {"state", p.status.state()},
                       {"schema_hash", p.status.schema_hash()},
                       {"schema_ok", p.schema_ok},
                       {"uptime_s", p.status.uptime_s()},
                       {"counters", counters}});
      }
      std::printf("%s\n", out.dump(2).c_str());
      return 0;
    }
    std::printf("%-11s %-40s %-16s %7s %5s  %s\n", "kind", "service", "host", "pid", "slots",
                "counters");
    for (const auto& p : all) {
      std::ostringstream counters;
      for (const auto& c : p.status.counters()) counters << c.name() << "=" << c.value() << " ";
      if (!p.schema_ok) counters << "SCHEMA MISMATCH (hash " << p.status.schema_hash() << ")";
      std::printf("%-11s %-40s %-16s %7u %5u  %s\n", p.status.kind().c_str(),
                  p.status.service_id().c_str(), p.status.host().c_str(), p.status.pid(),
                  p.status.slots(), counters.str().c_str());
    }
    std::printf("%zu service(s) on DDS domain %d\n", all.size(), args.flags.domain);
    return 0;
  });
}

}  // namespace pursuit::cli
