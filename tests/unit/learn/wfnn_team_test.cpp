// A team of WFNN behaviours in one learner (seed 001 §5-6): the member that acts is chosen from
// the observation (Fig. 3's dominance); every member learns from every step through its own
// reward view, or only from its own steps with share_experience off; the team checkpoints and
// loads as one learner.
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "pursuit/core/config_node.hpp"
#include "pursuit/core/errors.hpp"
#include "pursuit/learn/checkpoint_codec.hpp"
#include "counter_of.hpp"
#include "pursuit/learn/hosted_learner.hpp"
#include "pursuit/learn/learner_configs.hpp"
#include "pursuit/learn/learners.hpp"
#include "pursuit/learn/wfnn_team.hpp"

namespace pursuit::learn {
namespace {

// Three values: "seen" (a target is tracked), "x" (its error), "floor" (how much floor is open).
// View "chase" takes only steps that begin with seen on and pays -|x'|; view "roam" pays floor'.
LearnerSpec TeamSpec() {
  LearnerSpec spec{3, {-1.0, -1.0}, {1.0, 1.0}, 0.1, {"seen", "x", "floor"}, {}};
  spec.reward_views["chase"] = [](const Eigen::VectorXd& o, const Eigen::VectorXd&,
                                  const Eigen::VectorXd& next,
                                  bool terminated) -> std::optional<ViewedStep> {
    if (o[0] <= 0.5) return std::nullopt;
    return ViewedStep{-std::abs(next[1]), terminated};
  };
  spec.reward_views["roam"] = [](const Eigen::VectorXd&, const Eigen::VectorXd&,
                                 const Eigen::VectorXd& next,
                                 bool terminated) -> std::optional<ViewedStep> {
    return ViewedStep{next[2], terminated};
  };
  return spec;
}

constexpr const char* kTeam =
    "learner:\n"
    "  wfnn: {hidden: 8, wires: 3}\n"
    "  team:\n"
    "    members:\n"
    "      chaser: {acts_while: seen, inputs: [x], reward: chase}\n"
    "      roamer: {inputs: [floor], reward: roam, hidden: 6}\n";

LearnerConfigs Read(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  auto root = core::ConfigNode::LoadString(yaml, "experiment.yaml");
  for (const auto& o : overrides) root.ApplyOverride(o);
  LearnerConfigs configs;
  ApplyLearnerSections(root, configs, 1);
  root.Problems().ThrowIfAny();
  return configs;
}

std::string Problems(const std::string& yaml) {
  try {
    LearnerConfigs configs = Read(yaml);
    return FitLearners(configs, TeamSpec(), "wfnn-team");
  } catch (const std::exception& e) {
    return e.what();
  }
}

ExperienceStep Step(double seen, uint32_t step) {
  ExperienceStep s;
  s.key = {7, 0, step};
  s.behaviour = "wfnn-team";
  s.observation = (Eigen::VectorXd(3) << seen, 0.2, 0.5).finished();
  s.action = (Eigen::VectorXd(2) << 0.1, -0.1).finished();
  s.next_observation = (Eigen::VectorXd(3) << seen, 0.1, 0.6).finished();
  return s;
}

std::unique_ptr<HostedLearner> Fitted(LearnerConfigs& configs) {
  EXPECT_EQ(FitLearners(configs, TeamSpec(), "wfnn-team"), "");
  return FindLearner("wfnn-team")->host(configs);
}

TEST(WfnnTeam, TheFirstMemberWhoseConditionHoldsActsElseTheOneWithoutACondition) {
  std::vector<WfnnTeamMember> members(3);
  members[0].acts_while_index = 0;
  members[1].acts_while_index = -1;  // the default
  members[2].acts_while_index = 1;
  EXPECT_EQ(ActingMember(members, Eigen::Vector3d(1.0, 1.0, 0.0)), 0U);
  EXPECT_EQ(ActingMember(members, Eigen::Vector3d(0.0, 1.0, 0.0)), 2U);
  EXPECT_EQ(ActingMember(members, Eigen::Vector3d(0.0, 0.0, 0.0)), 1U);
}

TEST(WfnnTeam, MembersStartFromLearnerWfnnWithTheirOwnKeysAndSeeds) {
  LearnerConfigs configs = Read(kTeam);
  ASSERT_EQ(configs.wfnn_team.members.size(), 2U);
  const auto& chaser = configs.wfnn_team.members[0];
  const auto& roamer = configs.wfnn_team.members[1];
  EXPECT_EQ(chaser.name, "chaser");
  EXPECT_EQ(chaser.wfnn.hidden, 8);
  EXPECT_EQ(roamer.wfnn.hidden, 6);
  EXPECT_EQ(roamer.wfnn.wires, 3);
  EXPECT_NE(chaser.wfnn.seed, roamer.wfnn.seed);
  EXPECT_TRUE(configs.wfnn_team.share_experience);
  ASSERT_EQ(FitLearners(configs, TeamSpec(), "wfnn-team"), "");
  EXPECT_EQ(configs.wfnn_team.members[0].acts_while_index, 0);
  EXPECT_EQ(configs.wfnn_team.members[1].acts_while_index, -1);
  EXPECT_EQ(configs.wfnn_team.members[1].wfnn.action_size, 2);
}

TEST(WfnnTeam, EachMemberLearnsFromEveryStepItsViewTakes) {
  LearnerConfigs configs = Read(kTeam);
  auto team = Fitted(configs);
  for (uint32_t i = 0; i < 10; ++i) team->Receive(Step(i < 4 ? 1.0 : 0.0, i), false, 0.0);
  EXPECT_EQ(CounterOf(*team, "chaser_replay_size"), 4.0);  // the steps with a target seen
  EXPECT_EQ(CounterOf(*team, "chaser_viewed"), 4.0);
  EXPECT_EQ(CounterOf(*team, "chaser_not_viewed"), 6.0);
  EXPECT_EQ(CounterOf(*team, "roamer_replay_size"), 10.0);  // the chaser's steps too
}

TEST(WfnnTeam, WithoutSharingEachMemberLearnsOnlyFromTheStepsItActed) {
  LearnerConfigs configs = Read(kTeam, {"learner.team.share_experience=false"});
  auto team = Fitted(configs);
  for (uint32_t i = 0; i < 10; ++i) team->Receive(Step(i < 4 ? 1.0 : 0.0, i), false, 0.0);
  EXPECT_EQ(CounterOf(*team, "chaser_replay_size"), 4.0);
  EXPECT_EQ(CounterOf(*team, "roamer_replay_size"), 6.0);
  ExperienceStep other = Step(0.0, 11);
  other.behaviour = "hardwired";  // nobody in the team acted it
  team->Receive(other, false, 0.0);
  EXPECT_EQ(CounterOf(*team, "roamer_replay_size"), 6.0);
}

TEST(WfnnTeam, ATrainingActorActsEveryRowAndTheOthersWatch) {
  LearnerConfigs configs = Read(kTeam, {"learner.team.training_actor=roamer"});
  auto team = Fitted(configs);
  Matrix rows(2, 3);
  rows << 1.0, 0.3, 0.5, 0.0, 0.3, 0.5;
  team->Act({{1, 0, 0}, {2, 0, 0}}, rows);
  EXPECT_EQ(CounterOf(*team, "roamer_acted"), 2.0);
  EXPECT_EQ(CounterOf(*team, "chaser_acted"), 0.0);
  // The watching chaser still learns from the roamer's steps with a target seen.
  team->Receive(Step(1.0, 0), false, 0.0);
  EXPECT_EQ(CounterOf(*team, "chaser_replay_size"), 1.0);
}

TEST(WfnnTeam, ATeamOfOneCountsTheRowsItActed) {
  LearnerConfigs configs =
      Read("learner:\n  team:\n    members:\n      roamer: {inputs: [floor], reward: roam}\n");
  auto team = Fitted(configs);
  Matrix rows(3, 3);
  rows << 1.0, 0.3, 0.5, 0.0, 0.3, 0.5, 0.0, 0.1, 0.2;
  team->Act({{1, 0, 0}, {2, 0, 0}, {3, 0, 0}}, rows);
  EXPECT_EQ(CounterOf(*team, "roamer_acted"), 3.0);
}

TEST(WfnnTeam, ACheckpointLoadsAsATeamThatArbitratesAsTheHostedOneDid) {
  LearnerConfigs configs = Read(kTeam);
  auto team = Fitted(configs);
  for (uint32_t i = 0; i < 300; ++i) team->Receive(Step(i % 3 == 0 ? 1.0 : 0.0, i), false, 0.0);
  // The host's thread: it pays the debts while the checkpoint waits for them.
  std::atomic<bool> stop{false};
  std::thread worker([&] {
    while (!stop) team->Work(0.01, [&] { return stop.load(); });
  });
  const LearnerState state = team->Checkpoint({}, [] { return false; });
  stop = true;
  worker.join();
  // The roamer's 300 steps are past min_replay (200) and paid at 10 updates each; the chaser's
  // 100 are not yet.
  EXPECT_EQ(state.updates, 3000U);
  ASSERT_EQ(state.bytes.rfind(std::string(kWfnnTeamMagic), 0), 0U);

  WfnnTeamPolicy loaded(DeserializeWfnnTeam(state.bytes));
  loaded.SetExploration(false);
  EXPECT_EQ(loaded.Version(), state.version);
  // The same greedy actions as each member on its own rows: row 0 the chaser's, row 1 the
  // roamer's.
  Matrix rows(2, 3);
  rows << 1.0, 0.4, 0.2, 0.0, 0.4, 0.2;
  const Matrix team_actions = loaded.Act(rows);
  WfnnTeamCheckpoint parts = DeserializeWfnnTeam(state.bytes);
  EXPECT_TRUE(team_actions.row(0).isApprox(parts.learners[0]->GreedyActions(rows.topRows(1))));
  EXPECT_TRUE(team_actions.row(1).isApprox(parts.learners[1]->GreedyActions(rows.bottomRows(1))));

  // Restored into a fresh team, it re-serialises to the same bytes.
  LearnerConfigs again = Read(kTeam);
  auto fresh = Fitted(again);
  EXPECT_EQ(fresh->Restore(state.bytes, 0).bytes, state.bytes);
}

TEST(WfnnTeam, ACorruptOrForeignCheckpointIsRefusedWithTheProblem) {
  LearnerConfigs configs = Read(kTeam);
  auto team = Fitted(configs);
  std::string bytes = team->Checkpoint({}, [] { return false; }).bytes;
  std::string corrupt = bytes;
  corrupt[corrupt.size() / 2] ^= 0x5A;
  EXPECT_THROW(DeserializeWfnnTeam(corrupt), CheckpointFormatError);
  LearnerConfigs renamed = Read(
      "learner:\n  team:\n    members:\n      a: {acts_while: seen, inputs: [x]}\n"
      "      b: {inputs: [floor]}\n");
  auto other = Fitted(renamed);
  try {
    other->Restore(bytes, 0);
    FAIL() << "accepted";
  } catch (const CheckpointFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("members chaser, roamer, this learner's a, b"),
              std::string::npos)
        << e.what();
  }
}

TEST(WfnnTeam, BadTeamsAreRefusedNamingTheKey) {
  EXPECT_NE(Problems("learner: {team: {members: {a: {acts_while: seen}}}}")
                .find("one member needs no acts_while"),
            std::string::npos);
  EXPECT_NE(Problems("learner: {team: {members: {a: {acts_while: lamp, inputs: [x]}, b: {}}}}")
                .find("learner.team.members.a.acts_while names lamp, which the scenario does "
                      "not observe (it observes seen, x, floor)"),
            std::string::npos);
  EXPECT_NE(Problems("learner: {team: {members: {a: {reward: cheer}}}}")
                .find("learner.team.members.a.reward names cheer, which the scenario does not "
                      "offer (it offers chase, roam)"),
            std::string::npos);
  EXPECT_NE(Problems("learner: {team: {members: {a: {colour: red}}}}").find("colour: unknown key"),
            std::string::npos);
  EXPECT_NE(Problems("learner: {team: {members: {a: {}}, training_actor: b}}")
                .find("'b' is not a member; members: a"),
            std::string::npos);
  EXPECT_NE(Problems("learner: {wfnn: {}}").find("learner.team names no members"),
            std::string::npos);
  EXPECT_NE(Problems("learner: {team: {members: {a: {double_q: true}}}}")
                .find("double_q needs a target network (target_sync_every > 0)"),
            std::string::npos);
}

TEST(WfnnTeam, AMemberTakesDoubleQWithItsTargetNetwork) {
  LearnerConfigs configs = Read(kTeam, {"learner.team.members.chaser.double_q=true",
                                        "learner.team.members.chaser.target_sync_every=100"});
  ASSERT_EQ(FitLearners(configs, TeamSpec(), "wfnn-team"), "");
  EXPECT_TRUE(configs.wfnn_team.members[0].wfnn.double_q);
  EXPECT_EQ(configs.wfnn_team.members[0].wfnn.target_sync_every, 100);
  EXPECT_FALSE(configs.wfnn_team.members[1].wfnn.double_q);
}

}  // namespace
}  // namespace pursuit::learn
