// Checkpoints and resume (issue: training that survives): a WFNN run writes checkpoints with the
// coordinator's ledger through core::CheckpointStore, `pursuit train --resume <run-dir>` restores
// the newest valid one bit for bit and runs only the episodes not yet committed, a corrupted
// newest checkpoint costs one checkpoint, SIGINT writes a last checkpoint, and bad inputs of
// --resume are clear errors; a PPO run resumes from the checkpoint of a batch boundary.
// Domains 180-189, 213 and 214.
#include <gtest/gtest.h>

#include <signal.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "pursuit/core/checkpoint_store.hpp"
#include "pursuit/core/sha256.hpp"
#include "pursuit/services/child_process.hpp"
#include "test_support.hpp"

namespace pursuit::testing {
namespace {

const std::string kExperiment = SourceDir() + "/deploy/experiments/head-static-wfnn.yaml";
// Short runs without evaluation, on one simulator with two slots, with a replay ratio of 10
// (the experiment's 300 would make each checkpoint wait longer for the learner's debt).
const std::string kShort =
    " --log-level warn --set eval.scenarios=[] --set services.simulators=1 --set services.slots=2"
    " --set learner.replay_ratio=10";

std::vector<std::string> Lines(const std::string& path) {
  std::vector<std::string> lines;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) lines.push_back(line);
  }
  return lines;
}

void ExpectEveryTransitionOnce(const nlohmann::json& report, int episodes) {
  EXPECT_EQ(report["episodes"], episodes);
  EXPECT_EQ(report["episode_returns"].size(), static_cast<size_t>(episodes));
  const auto& t = report["transitions"];
  EXPECT_EQ(t["committed_episodes"], episodes);
  EXPECT_EQ(t["failed_episodes"], 0);
  EXPECT_EQ(t["sum_of_episode_lengths"], report["env_steps"]);
  EXPECT_EQ(t["published"], report["env_steps"]);
  EXPECT_EQ(t["received_by_learners"], report["env_steps"]);
  EXPECT_EQ(t["duplicates_at_learners"], 0);
  EXPECT_EQ(t["duplicates_dropped"], 0);
  // Every committed transition is in the replay buffer (far below its capacity here).
  EXPECT_EQ(report["checkpoint"]["replay_transitions"], report["env_steps"]);
}

TEST(Resume, RestoresTheCheckpointBitForBitAndRunsOnlyTheMissingEpisodes) {
  const std::string out = FreshDir("resume");
  auto r = RunCommand(Bin("pursuit") + " train " + kExperiment + " --out " + out +
                      " --domain 180 --set train.episodes=8 --set train.checkpoint_every=4" + kShort);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto first = ReadJson(out + "/report.json");
  ExpectEveryTransitionOnce(first, 8);
  // A periodic checkpoint after 4 episodes and the last one after 8.
  ASSERT_EQ(first["checkpoints"]["written"].size(), 2u);
  EXPECT_EQ(first["checkpoints"]["written"][0]["episodes_done"], 4);
  EXPECT_EQ(first["checkpoint"]["seq"], 2);
  const std::string saved_path = out + "/checkpoints/ckpt-000002.learner";
  EXPECT_EQ(first["checkpoint"]["path"], saved_path);
  const std::string saved = ReadText(saved_path);
  ASSERT_FALSE(saved.empty());
  EXPECT_EQ(first["checkpoint"]["sha256"], core::Sha256Hex(saved));
  // `latest` is the newest learner file, which eval and probe read.
  EXPECT_EQ(std::filesystem::read_symlink(out + "/checkpoints/latest").string(),
            "ckpt-000002.learner");
  EXPECT_TRUE(std::filesystem::exists(out + "/checkpoints/ckpt-000002.ledger"));
  const auto ledger = nlohmann::json::parse(ReadText(out + "/checkpoints/ckpt-000002.ledger"));
  EXPECT_EQ(ledger["episodes_done"], 8);
  EXPECT_EQ(ledger["next_episode_id"], 8);
  EXPECT_EQ(ledger["env_steps"], first["env_steps"]);
  EXPECT_EQ(ledger["metrics_rows"], 2);

  r = RunCommand(Bin("pursuit") + " train --resume " + out +
                 " --domain 181 --log-level warn --set train.episodes=12");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto report = ReadJson(out + "/report.json");
  ExpectEveryTransitionOnce(report, 12);
  const auto& resumed = report["resumed"];
  EXPECT_EQ(resumed["from_checkpoint_seq"], 2);
  // The learner, right after loading and before acting or learning, re-serialised itself: the
  // bytes (weights, optimiser, scaling, replay buffer, RNGs) equal those saved.
  EXPECT_EQ(resumed["identical"], true);
  EXPECT_EQ(resumed["restored_sha256"], core::Sha256Hex(saved));
  EXPECT_EQ(resumed["restored_transitions"], first["checkpoint"]["replay_transitions"]);
  EXPECT_EQ(resumed["restored_updates"], first["checkpoint"]["replay_updates"]);
  EXPECT_EQ(resumed["episodes_before"], 8);
  EXPECT_EQ(resumed["episodes_this_session"], 4);
  EXPECT_GT(resumed["resume_s"].get<double>(), 0.0);
  EXPECT_GT(report["checkpoint"]["replay_updates"].get<uint64_t>(),
            first["checkpoint"]["replay_updates"].get<uint64_t>());
  // The first 8 episodes' returns are the ledger's; 4 more follow.
  for (size_t i = 0; i < 8; ++i) EXPECT_EQ(report["episode_returns"][i], first["episode_returns"][i]);
  // One metrics.csv: the header and a row per 4 episodes, continuing.
  const auto lines = Lines(out + "/metrics.csv");
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0].rfind("iteration,episodes,", 0), 0u);
  EXPECT_EQ(lines[3].rfind("2,12,", 0), 0u) << lines[3];
  // The last 3 checkpoints are kept: the two of the first session and the one at the end.
  EXPECT_EQ(report["checkpoint"]["seq"], 3);
  EXPECT_EQ(core::CheckpointStore(out + "/checkpoints").Kept(), (std::vector<uint64_t>{1, 2, 3}));
}

// A short PPO run (seed 002's direct snake): batches of 256 steps, a checkpoint every 2 updates.
const std::string kPpoExperiment = SourceDir() + "/deploy/experiments/snake-direct.yaml";
const std::string kPpoShort =
    " --log-level warn --set eval.scenarios=[] --set services.simulators=1 --set services.slots=2"
    " --set ppo.timesteps_per_batch=256 --set train.checkpoint_every=2";

// Every streamed transition reached the learner once, and the learner learned from exactly
// `iterations` batches of them.
void ExpectEveryPpoStepOnce(const nlohmann::json& report, int iterations) {
  const auto& t = report["transitions"];
  EXPECT_EQ(t["received_by_learners"], t["published"]);
  EXPECT_EQ(t["duplicates_at_learners"], 0);
  EXPECT_EQ(t["version_regressions"], 0);
  EXPECT_EQ(report["ppo_iterations"], iterations);
  EXPECT_EQ(report["checkpoint"]["replay_updates"], iterations);
  EXPECT_EQ(report["checkpoint"]["replay_transitions"], iterations * 256);  // steps learned
}

TEST(Resume, APpoRunResumesFromTheCheckpointOfABatchBoundary) {
  const std::string out = FreshDir("resume-ppo");
  auto r = RunCommand(Bin("pursuit") + " train " + kPpoExperiment + " --out " + out +
                      " --domain 213 --set ppo.iterations=4" + kPpoShort);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto first = ReadJson(out + "/report.json");
  ExpectEveryPpoStepOnce(first, 4);
  // A checkpoint after update 2 (the learner as it was right then, with the ledger of that
  // batch boundary) and the last one after update 4.
  ASSERT_EQ(first["checkpoints"]["written"].size(), 2u) << first["checkpoints"].dump();
  EXPECT_EQ(first["checkpoints"]["written"][0]["replay_updates"], 2);
  const auto ledger = nlohmann::json::parse(ReadText(out + "/checkpoints/ckpt-000001.ledger"));
  EXPECT_EQ(ledger["metrics_rows"], 2);
  EXPECT_EQ(ledger["streamed_steps"], 512);
  const std::string saved = ReadText(out + "/checkpoints/ckpt-000002.learner");

  r = RunCommand(Bin("pursuit") + " train --resume " + out +
                 " --domain 214 --log-level warn --set ppo.iterations=6");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto report = ReadJson(out + "/report.json");
  ExpectEveryPpoStepOnce(report, 6);
  const auto& resumed = report["resumed"];
  EXPECT_EQ(resumed["from_checkpoint_seq"], 2);
  EXPECT_EQ(resumed["identical"], true);
  EXPECT_EQ(resumed["restored_sha256"], core::Sha256Hex(saved));
  EXPECT_EQ(resumed["restored_updates"], 4);
  // One metrics.csv: the header and a row per update, continuing.
  const auto lines = Lines(out + "/metrics.csv");
  ASSERT_EQ(lines.size(), 7u);
  EXPECT_EQ(lines[5].rfind("5,", 0), 0u) << lines[5];
  EXPECT_EQ(lines[6].rfind("6,", 0), 0u) << lines[6];
  // The first session's committed episodes keep their returns.
  for (size_t i = 0; i < first["episode_returns"].size(); ++i) {
    EXPECT_EQ(report["episode_returns"][i], first["episode_returns"][i]);
  }
}

TEST(Resume, CorruptedNewestCheckpointFallsBackToThePreviousOne) {
  const std::string out = FreshDir("resume-corrupt");
  auto r = RunCommand(Bin("pursuit") + " train " + kExperiment + " --out " + out +
                      " --domain 182 --set train.episodes=8 --set train.checkpoint_every=4" + kShort);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto first = ReadJson(out + "/report.json");
  ASSERT_EQ(first["checkpoint"]["seq"], 2);
  const std::string older = ReadText(out + "/checkpoints/ckpt-000001.learner");
  {  // flip one byte in the middle of the newest learner file
    std::fstream f(out + "/checkpoints/ckpt-000002.learner",
                   std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(static_cast<std::streamoff>(older.size() / 2));
    char c = 0;
    f.get(c);
    f.seekp(static_cast<std::streamoff>(older.size() / 2));
    f.put(static_cast<char>(c ^ 0x5a));
  }
  r = RunCommand(Bin("pursuit") + " train --resume " + out + " --domain 183 --log-level warn");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto report = ReadJson(out + "/report.json");
  const auto& resumed = report["resumed"];
  EXPECT_EQ(resumed["from_checkpoint_seq"], 1);
  EXPECT_EQ(resumed["identical"], true);
  EXPECT_EQ(resumed["restored_sha256"], core::Sha256Hex(older));
  ASSERT_EQ(resumed["rejected"].size(), 1u);
  const std::string why = resumed["rejected"][0];
  EXPECT_NE(why.find("ckpt-000002.learner"), std::string::npos) << why;
  EXPECT_NE(why.find("corrupted"), std::string::npos) << why;
  // Checkpoint 1 had 4 episodes: the other 4 ran again, with their ids and seeds.
  EXPECT_EQ(resumed["episodes_before"], 4);
  EXPECT_EQ(resumed["episodes_this_session"], 4);
  ExpectEveryTransitionOnce(report, 8);
  for (size_t i = 0; i < 4; ++i) EXPECT_EQ(report["episode_returns"][i], first["episode_returns"][i]);
  // metrics.csv's row written after checkpoint 1 is kept aside, not lost.
  EXPECT_EQ(Lines(out + "/metrics.csv").size(), 3u);
  EXPECT_EQ(Lines(out + "/metrics-discarded.csv").size(), 1u);
}

TEST(Resume, SigintWritesALastCheckpointThatAResumeContinues) {
  const std::string out = FreshDir("resume-sigint");
  services::ChildProcess train(
      {Bin("pursuit"), "train", kExperiment, "--out", out, "--domain", "184", "--log-level",
       "warn", "--set", "train.episodes=400", "--set", "train.checkpoint_every=0", "--set",
       "eval.scenarios=[]", "--set", "services.simulators=1", "--set", "services.slots=2", "--set",
       "learner.replay_ratio=10"},
      out + "-train.log");
  // Stop it once a few episodes are committed (metrics rows come every 4).
  for (int i = 0; i < 600 && Lines(out + "/metrics.csv").size() < 3; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_GE(Lines(out + "/metrics.csv").size(), 3u) << ReadText(out + "-train.log");
  train.Signal(SIGINT);
  const auto rc = train.Wait(120.0);
  ASSERT_TRUE(rc.has_value());
  EXPECT_EQ(*rc, 130) << ReadText(out + "-train.log");
  const auto stopped = ReadJson(out + "/report.json");
  ASSERT_TRUE(stopped.contains("checkpoint")) << stopped.dump(2);
  const uint64_t done = stopped["episodes"];
  EXPECT_GE(done, 8u);
  EXPECT_LT(done, 400u);
  const auto ledger = nlohmann::json::parse(ReadText(out + "/checkpoints/ckpt-000001.ledger"));
  EXPECT_EQ(ledger["episodes_done"], done);  // nothing committed is lost
  EXPECT_EQ(ledger["env_steps"], stopped["env_steps"]);
  EXPECT_EQ(stopped["checkpoint"]["replay_transitions"], stopped["env_steps"]);

  const auto r = RunCommand(Bin("pursuit") + " train --resume " + out + " --domain 185 " +
                            "--log-level warn --set train.episodes=" + std::to_string(done + 4));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto report = ReadJson(out + "/report.json");
  EXPECT_EQ(report["resumed"]["identical"], true);
  EXPECT_EQ(report["resumed"]["episodes_before"], done);
  ExpectEveryTransitionOnce(report, static_cast<int>(done + 4));
}

TEST(Resume, BadInputsAreClearErrors) {
  const std::string dir = FreshDir("resume-bad");
  std::filesystem::create_directories(dir + "/empty");
  auto r = RunCommand(Bin("pursuit") + " train --resume " + dir + "/no-such-run --domain 186");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("no-such-run: no such run directory"), std::string::npos) << r.output;

  r = RunCommand(Bin("pursuit") + " train --resume " + dir + "/empty --domain 186");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("no config.yaml in it"), std::string::npos) << r.output;

  r = RunCommand(Bin("pursuit") + " train " + kExperiment + " --resume " + dir + "/empty");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("not both"), std::string::npos) << r.output;
  r = RunCommand(Bin("pursuit") + " train " + kExperiment + " --attach --restart-failed --domain 186");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--restart-failed restarts the services pursuit train starts"),
            std::string::npos)
      << r.output;
  r = RunCommand(Bin("pursuit") + " train --domain 186");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("give an experiment YAML, or --resume <run-dir>"), std::string::npos)
      << r.output;

  // A run directory without checkpoints.
  const std::string run = dir + "/run";
  std::filesystem::create_directories(run);
  std::filesystem::copy_file(kExperiment, run + "/config.yaml");
  r = RunCommand(Bin("pursuit") + " train --resume " + run + " --domain 186");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("no checkpoints directory"), std::string::npos) << r.output;

  // Checkpoints that are all corrupt: each rejected file is named with the reason.
  core::CheckpointStore store(run + "/checkpoints");
  store.Save({{"learner", "pursuit-wfnn one"}, {"ledger", "{}"}});
  store.Save({{"learner", "pursuit-wfnn two"}, {"ledger", "{}"}});
  WriteFile(run + "/checkpoints/ckpt-000001.learner", "pursuit-wfnn 0ne");
  std::filesystem::resize_file(run + "/checkpoints/ckpt-000002.learner", 3);
  r = RunCommand(Bin("pursuit") + " train --resume " + run + " --domain 186");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("no valid checkpoint in " + run + "/checkpoints"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("ckpt-000002.learner: 3 bytes, the manifest says"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("ckpt-000001.learner: sha256"), std::string::npos) << r.output;

  // A resume of a run whose behaviour has no checkpoints.
  const std::string tpm = dir + "/tpm";
  std::filesystem::create_directories(tpm);
  std::filesystem::copy_file(SourceDir() + "/deploy/experiments/head-tpm.yaml",
                             tpm + "/config.yaml");
  r = RunCommand(Bin("pursuit") + " train --resume " + tpm + " --domain 186");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("the run trains tpm, which learns nothing; resuming supports the runs "
                          "of a learner (ppo, wfnn, wfnn-team)"),
            std::string::npos)
      << r.output;

  // A valid checkpoint whose ledger is not one.
  std::filesystem::remove_all(run + "/checkpoints");
  core::CheckpointStore(run + "/checkpoints").Save({{"learner", "x"}, {"ledger", "{}"}});
  r = RunCommand(Bin("pursuit") + " train --resume " + run + " --domain 186");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("ckpt-000001.ledger is unusable"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace pursuit::testing
