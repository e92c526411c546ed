// DDS Security (deploy/security/make-credentials.sh, deploy/dds/secure.xml): a secure run
// completes; a participant without credentials reads none of its experience and its actions reach
// nobody; an authenticated identity without permission for a topic cannot write it. This test
// process itself stays on the plain profile: it plays the participant without credentials.
// A service whose handshake with a peer never ends starts again on a new participant, once per
// peer. Domains 176-179.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <thread>

#include "pursuit/msg/controlPubSubTypes.h"
#include "pursuit/msg/experiencePubSubTypes.h"
#include "pursuit/msg/statusPubSubTypes.h"
#include "pursuit/services/child_process.hpp"
#include "pursuit/services/topics.hpp"
#include "pursuit/transport/reader.hpp"
#include "pursuit/transport/writer.hpp"
#include "test_support.hpp"

namespace pursuit::testing {
namespace {

using services::ChildProcess;

const std::string kExperiment = SourceDir() + "/deploy/experiments/head-tpm.yaml";

// Made once per test process, in a directory of its own (ctest runs these tests in parallel),
// removed when the process ends. Each is a lab of its own, with its own certificate authority.
struct CredentialsDir {
  explicit CredentialsDir(const std::string& name = "security-credentials")
      : path(FreshDir(name + "-" + std::to_string(::getpid()))) {
    const auto r = RunCommand(SourceDir() + "/deploy/security/make-credentials.sh " + path);
    EXPECT_EQ(r.exit_code, 0) << r.output;
  }
  ~CredentialsDir() { std::filesystem::remove_all(path); }
  const std::string path;
};

const std::string& Credentials() {
  static const CredentialsDir dir;
  return dir.path;
}

std::vector<std::string> SecureEnv(const std::string& identity = "") {
  std::vector<std::string> env{"/usr/bin/env", "PURSUIT_DDS_PROFILE=secure",
                               "PURSUIT_SECURITY_DIR=" + Credentials()};
  if (!identity.empty()) env.push_back("PURSUIT_IDENTITY=" + identity);
  return env;
}

std::vector<std::string> Secure(std::vector<std::string> argv, const std::string& identity = "") {
  auto full = SecureEnv(identity);
  full.insert(full.end(), argv.begin(), argv.end());
  return full;
}

// Services on `domain` under the secure profile; the simulator is "simulator-secure".
std::vector<ChildProcess> SecureServices(const std::string& domain, const std::string& logs) {
  std::filesystem::create_directories(logs);
  std::vector<ChildProcess> p;
  p.emplace_back(Secure({Bin("pursuit-simulator"), "--domain", domain, "--slots", "2", "--id",
                         "simulator-secure"}),
                 logs + "/simulator.log");
  for (const char* s : {"pursuit-perception", "pursuit-learner", "pursuit-evaluator"}) {
    p.emplace_back(Secure({Bin(s), "--domain", domain}), logs + "/" + s + ".log");
  }
  return p;
}

double StepsPerSecond(const nlohmann::json& report) {
  return report["env_steps"].get<double>() / report["train_s"].get<double>();
}

TEST(Security, ASecureRunCompletesWithEveryTransitionCountedOnce) {
  const std::string out = FreshDir("security-run");
  const std::string train_log = out + "-train.log";
  std::filesystem::remove(train_log);
  ChildProcess train(Secure({Bin("pursuit"), "train", kExperiment, "--domain", "176", "--out", out,
                             "--set", "train.episodes=8", "--set", "eval.scenarios=[head/static]",
                             "--set", "eval.episodes=2"}),
                     train_log);
  // It takes 6 s, 15-21 s under the sanitizers: a run still going after 200 s has stalled, and
  // its logs say where.
  const std::optional<int> rc = train.Wait(200.0);
  ASSERT_TRUE(rc.has_value()) << "the secure run did not end in 200 s\n"
                              << ReadText(train_log) << ServiceLogs(out + "/logs");
  ASSERT_EQ(*rc, 0) << ReadText(train_log) << ServiceLogs(out + "/logs");
  const auto report = ReadJson(out + "/report.json");
  const auto& t = report["transitions"];
  EXPECT_EQ(report["episodes"], 8);
  EXPECT_EQ(t["published"], report["env_steps"]);
  EXPECT_EQ(t["received_by_learners"], report["env_steps"]);
  EXPECT_EQ(t["duplicates_at_learners"], 0);
  EXPECT_TRUE(report["eval"].contains("head/static")) << report.dump();
  // The same run in the clear, for the figure only (docs/results/multihost.md measures it).
  const std::string plain_out = FreshDir("security-plain-run");
  const auto plain = RunCommand(Bin("pursuit") + " train " + kExperiment +
                                " --domain 176 --out " + plain_out +
                                " --set train.episodes=8 --set eval.scenarios=[]");
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  std::printf("secure %.0f steps/s, plain %.0f steps/s\n", StepsPerSecond(report),
              StepsPerSecond(ReadJson(plain_out + "/report.json")));
}

TEST(Security, AParticipantWithoutCredentialsReadsNoExperienceAndItsActionsReachNobody) {
  const std::string out = FreshDir("security-intruder");
  auto services = SecureServices("177", out + "-logs");
  // The intruder: this process, plain profile, on the same domain, reading experience and status
  // and writing actions to the secure simulator.
  transport::Participant intruder({177, "intruder"});
  std::atomic<int> experience{0}, statuses{0};
  transport::Reader<msg::ExperiencePubSubType> experience_reader(
      intruder, services::topics::kExperience, transport::Purpose::kExperience,
      [&](msg::Experience&&) { ++experience; });
  transport::Reader<msg::ServiceStatusPubSubType> status_reader(
      intruder, services::topics::kStatus, transport::Purpose::kHeartbeat,
      [&](msg::ServiceStatus&&) { ++statuses; });
  transport::Writer<msg::ActionBatchPubSubType> actions(
      intruder, services::topics::ActionTopic("simulator-secure"), transport::Purpose::kRouted);
  ChildProcess train(Secure({Bin("pursuit"), "train", kExperiment, "--attach", "--domain", "177",
                             "--out", out, "--set", "train.episodes=4", "--set",
                             "eval.scenarios=[]"}),
                     out + "-train.log");
  std::optional<int> rc;
  int writes = 0;
  while (!(rc = train.Wait(0.05))) {
    msg::ActionBatch batch;
    batch.simulator_id("simulator-secure");
    for (uint32_t env = 0; env < 2; ++env) {
      msg::ActionRow row;
      row.env_id(env);
      row.values({1e6f, -1e6f});
      batch.rows().push_back(row);
    }
    actions.Write(batch);
    ++writes;
    ASSERT_LT(writes, 4000) << "the secure run did not end";
  }
  ASSERT_EQ(*rc, 0) << ReadText(out + "-train.log");
  const auto report = ReadJson(out + "/report.json");
  EXPECT_EQ(report["episodes"], 4);
  EXPECT_EQ(report["transitions"]["received_by_learners"], report["env_steps"]);
  std::printf("intruder wrote %d action batches; matched %d readers, read %d experience and %d "
              "status samples\n",
              writes, actions.MatchedReaders(), experience.load(), statuses.load());
  EXPECT_EQ(experience.load(), 0);
  EXPECT_EQ(statuses.load(), 0);
  EXPECT_EQ(actions.MatchedReaders(), 0);
  EXPECT_EQ(experience_reader.MatchedWriters(), 0);
}

TEST(Security, AnIdentityWithoutPermissionForATopicCannotWriteIt) {
  const std::string out = FreshDir("security-observer");
  auto services = SecureServices("178", out + "-logs");
  // pursuit-observer may read service status: it is let in and sees the services...
  CommandResult observed;
  WaitUntil(
      [&] {
        observed = RunCommand(ShellCommand(Secure({Bin("pursuit"), "status", "--domain", "178", "--wait",
                                            "1.5"},
                                           "pursuit-observer")));
        return observed.output.find("4 service(s)") != std::string::npos;
      },
      60.0);
  EXPECT_NE(observed.output.find("4 service(s)"), std::string::npos) << observed.output;
  // (a participant without credentials, meanwhile, sees none of them)
  const auto plain = RunCommand(Bin("pursuit") + " status --domain 178 --wait 1.5");
  EXPECT_NE(plain.output.find("0 service(s)"), std::string::npos) << plain.output;
  // ...but may not publish episode commands: its coordinator cannot make the writer.
  const auto train = RunCommand(ShellCommand(Secure({Bin("pursuit"), "train", kExperiment, "--attach",
                                              "--domain", "178", "--out", out, "--set",
                                              "train.episodes=2", "--set", "eval.scenarios=[]"},
                                             "pursuit-observer")));
  EXPECT_NE(train.exit_code, 0) << train.output;
  EXPECT_NE(train.output.find("cannot create DDS writer"), std::string::npos) << train.output;
  EXPECT_NE(train.output.find("permitted"), std::string::npos) << train.output;
}

// Fast DDS 2.9 sometimes leaves a handshake open for good (handshake_recovery.hpp); that cannot
// be caused on purpose, but a peer from another lab leaves one open the same way. The peer's
// identity, pursuit-learner, gives it a GUID prefix (f2.37...: DDS Security derives it from the
// certificate's subject) greater than perception's (df.31...), so perception sends the handshake
// request; the peer cannot verify perception's certificate and never replies. Perception starts
// again on a new participant after 8 s, does not do so a second time for the same peer, and serves
// on.
TEST(Security, AServiceWhoseHandshakeNeverEndsStartsAgainOnceAndServesOn) {
  const std::string out = FreshDir("security-stall");
  const std::string log = out + "-perception.log";
  std::filesystem::remove(log);
  ChildProcess perception(Secure({Bin("pursuit-perception"), "--domain", "179", "--log-level",
                                  "debug"}),
                          log);
  ASSERT_TRUE(WaitUntil([&] { return ReadText(log).find("ready") != std::string::npos; }, 60.0))
      << ReadText(log);
  static const CredentialsDir other_lab("security-other-lab");
  // Under LeakSanitizer, Fast DDS's refusal of a certificate it cannot verify leaks OpenSSL
  // objects (in libfastrtps, not here), and the leak report would replace the peer's output.
  const char* asan = std::getenv("ASAN_OPTIONS");
  const std::string asan_options =
      std::string("ASAN_OPTIONS=") + (asan != nullptr ? std::string(asan) + ":" : "") +
      "detect_leaks=0";
  const auto foreign = RunCommand(ShellCommand(
      {"/usr/bin/env", asan_options, "PURSUIT_DDS_PROFILE=secure",
       "PURSUIT_SECURITY_DIR=" + other_lab.path, "PURSUIT_IDENTITY=pursuit-learner",
       Bin("pursuit"), "status", "--domain", "179", "--wait", "14"}));
  EXPECT_NE(foreign.output.find("0 service(s)"), std::string::npos) << foreign.output;
  const std::string text = ReadText(log);
  const auto count = [&](const std::string& what) {
    size_t n = 0;
    for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("after 8 s (a Fast DDS 2.9 stall); this service starts again on a new "
                  "participant"),
            1u)
      << text;
  EXPECT_EQ(count("ready"), 2u) << text;
  // Its second participant is the one on the domain now, and this lab's commands hear it.
  CommandResult status;
  WaitUntil(
      [&] {
        status = RunCommand(ShellCommand(
            Secure({Bin("pursuit"), "status", "--domain", "179", "--wait", "1.5"})));
        return status.output.find("1 service(s)") != std::string::npos;
      },
      60.0);
  EXPECT_NE(status.output.find("perception"), std::string::npos) << status.output;
  EXPECT_NE(status.output.find("1 service(s)"), std::string::npos) << status.output;
}

}  // namespace
}  // namespace pursuit::testing
