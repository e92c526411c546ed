#pragma once
// A team of WFNN behaviours in one learner (seed 001 §5-6): each member is a WFNN learner with
// its own state (learner.wfnn.inputs), reward view and hyperparameters, all acting in one robot.
// Which member acts on a row is decided from the row's observation alone (Fig. 3: "target
// pursuit dominates wandering when a target has been identified"): the first member whose
// `acts_while` value is on (> 0.5), else the last member that has no `acts_while`. Every member learns from every
// transition, whoever acted it, through its own reward view ("learning from other behaviours");
// with share_experience off, only from the steps it acted itself.
//
// Checkpoint format (little-endian, version kWfnnTeamFormatVersion):
//   "pursuit-wfnn-team" | u32 format version | u32 member count |
//   per member: str name | str acts_while ("" for none) | i32 acts_while index (-1) |
//               str reward view ("" for the env's) | str WFNN checkpoint bytes (wfnn.hpp) |
//   u64 FNV-1a hash of every preceding byte.   (str = u32 length + bytes)

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "pursuit/learn/policy.hpp"
#include "pursuit/learn/reward_view.hpp"
#include "pursuit/learn/wfnn.hpp"
#include "pursuit/learn/wfnn_config.hpp"

namespace pursuit::learn {

inline constexpr std::string_view kWfnnTeamAlgorithm = "wfnn-team";
inline constexpr std::string_view kWfnnTeamMagic = "pursuit-wfnn-team";
inline constexpr uint32_t kWfnnTeamFormatVersion = 1;

struct WfnnTeamMember {
  std::string name;         // "wander", "servo": the key under learner.team.members
  WfnnConfig wfnn;          // learner.wfnn, then the member's own keys
  std::string acts_while;   // observation value that makes it act when on; "" for none
  int acts_while_index = -1;  // its index in the observation (FitLearners)
  RewardView reward_view;   // wfnn.reward's view (FitLearners); empty: the env's reward
  // Replay updates owed per transition it takes; < 0: learner.replay_ratio. Behaviours see
  // different amounts of experience (servoing only the tracked steps).
  double replay_ratio = -1.0;
};

struct WfnnTeamConfig {
  std::vector<WfnnTeamMember> members;  // in the order they are tried for acting
  // Every member learns from every transition (seed 001 §6); false: from its own steps only.
  bool share_experience = true;
  // "" (arbitrate, as Fig. 3) or a member's name: that member acts on every row in training,
  // the others only watch (the seed's experiment in which servoing learns from data gathered
  // while wandering). Evaluation always arbitrates.
  std::string training_actor;
};

// The member that acts on `observation`: the first whose acts_while value is > 0.5, else the
// last with no acts_while (FitLearners makes sure there is one). Members must not be empty.
size_t ActingMember(const std::vector<WfnnTeamMember>& members,
                    const Eigen::Ref<const Eigen::VectorXd>& observation);

// The rows of `observations` each member answers: by ActingMember, or all of them by member
// `only` when it is >= 0 (learner.team.training_actor).
std::vector<std::vector<Eigen::Index>> RowsByMember(const std::vector<WfnnTeamMember>& members,
                                                    const Matrix& observations, int only = -1);
// `rows` of `m`, in that order, and back.
Matrix GatherRows(const Matrix& m, const std::vector<Eigen::Index>& rows);
void ScatterRows(const Matrix& part, const std::vector<Eigen::Index>& rows, Matrix& into);

// Serialises members' learners (one per member, in order) as a team checkpoint.
std::string SerializeWfnnTeam(const std::vector<WfnnTeamMember>& members,
                              const std::vector<std::shared_ptr<WfnnLearner>>& learners);
struct WfnnTeamCheckpoint {
  std::vector<WfnnTeamMember> members;  // names and arbitration (no reward views)
  std::vector<std::shared_ptr<WfnnLearner>> learners;
  std::vector<std::string> reward_views;  // the view names the members learned with
};
// Throws CheckpointFormatError naming the problem.
WfnnTeamCheckpoint DeserializeWfnnTeam(const std::string& bytes);

// The team as a Policy (evaluation): each row answered by its acting member. Version is the sum
// of the members' versions.
class WfnnTeamPolicy final : public Policy {
 public:
  // Untrained members from `config` (which must have members).
  explicit WfnnTeamPolicy(const WfnnTeamConfig& config);
  explicit WfnnTeamPolicy(WfnnTeamCheckpoint checkpoint);
  std::string Name() const override { return std::string(kWfnnTeamAlgorithm); }
  int ObservationSize() const override;
  int ActionSize() const override;
  Matrix Act(const Matrix& observations) override;
  unsigned Version() const override;
  void SetExploration(bool on);

 private:
  std::vector<WfnnTeamMember> members_;
  std::vector<std::shared_ptr<WfnnLearner>> learners_;
};

}  // namespace pursuit::learn
