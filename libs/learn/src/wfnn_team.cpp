// The WFNN team's arbitration, checkpoint format and evaluation policy (wfnn_team.hpp).

#include "pursuit/learn/wfnn_team.hpp"

#include <cstring>
#include <stdexcept>
#include <utility>

#include "pursuit/learn/checkpoint_codec.hpp"

namespace pursuit::learn {

size_t ActingMember(const std::vector<WfnnTeamMember>& members,
                    const Eigen::Ref<const Eigen::VectorXd>& observation) {
  size_t fallback = members.size() - 1;
  for (size_t m = 0; m < members.size(); ++m) {
    const int i = members[m].acts_while_index;
    if (i < 0) {
      fallback = m;  // the last member with no condition acts when no condition holds
    } else if (i < observation.size() && observation(i) > 0.5) {
      return m;
    }
  }
  return fallback;
}

std::vector<std::vector<Eigen::Index>> RowsByMember(const std::vector<WfnnTeamMember>& members,
                                                    const Matrix& observations, int only) {
  std::vector<std::vector<Eigen::Index>> rows_of(members.size());
  for (Eigen::Index r = 0; r < observations.rows(); ++r) {
    const size_t m = only >= 0 ? static_cast<size_t>(only)
                               : ActingMember(members, observations.row(r).transpose());
    rows_of[m].push_back(r);
  }
  return rows_of;
}

Matrix GatherRows(const Matrix& m, const std::vector<Eigen::Index>& rows) {
  Matrix part(static_cast<Eigen::Index>(rows.size()), m.cols());
  for (size_t i = 0; i < rows.size(); ++i) part.row(static_cast<Eigen::Index>(i)) = m.row(rows[i]);
  return part;
}

void ScatterRows(const Matrix& part, const std::vector<Eigen::Index>& rows, Matrix& into) {
  for (size_t i = 0; i < rows.size(); ++i) into.row(rows[i]) = part.row(static_cast<Eigen::Index>(i));
}

std::string SerializeWfnnTeam(const std::vector<WfnnTeamMember>& members,
                              const std::vector<std::shared_ptr<WfnnLearner>>& learners) {
  codec::ByteWriter w;
  w.PutRaw(kWfnnTeamMagic);
  w.Put<uint32_t>(kWfnnTeamFormatVersion);
  w.Put<uint32_t>(static_cast<uint32_t>(members.size()));
  for (size_t m = 0; m < members.size(); ++m) {
    w.PutString(members[m].name);
    w.PutString(members[m].acts_while);
    w.Put<int32_t>(members[m].acts_while_index);
    w.PutString(members[m].wfnn.reward);
    w.PutString(learners[m]->Serialize());
  }
  w.Put<uint64_t>(codec::Fnv1a64(w.Bytes()));
  return std::move(w.Bytes());
}

WfnnTeamCheckpoint DeserializeWfnnTeam(const std::string& bytes) {
  codec::ByteReader r(bytes, "wfnn-team checkpoint");
  if (bytes.compare(0, kWfnnTeamMagic.size(), kWfnnTeamMagic) != 0) {
    r.Fail("not a WFNN team checkpoint (does not start with '" + std::string(kWfnnTeamMagic) +
           "')");
  }
  if (bytes.size() < kWfnnTeamMagic.size() + sizeof(uint64_t)) r.Fail("truncated");
  uint64_t stored_hash = 0;
  std::memcpy(&stored_hash, bytes.data() + bytes.size() - sizeof(uint64_t), sizeof(uint64_t));
  if (codec::Fnv1a64(std::string_view(bytes.data(), bytes.size() - sizeof(uint64_t))) !=
      stored_hash) {
    r.Fail("checksum mismatch: the data is corrupt");
  }
  r.GetRaw(kWfnnTeamMagic.size(), "magic");
  const auto version = r.Get<uint32_t>("format version");
  if (version != kWfnnTeamFormatVersion) {
    r.Fail("format version " + std::to_string(version) + " is not supported (this build reads " +
           std::to_string(kWfnnTeamFormatVersion) + ")");
  }
  const auto count = r.Get<uint32_t>("member count");
  if (count < 1 || count > 16) r.Fail("member count " + std::to_string(count) + " not in [1, 16]");
  WfnnTeamCheckpoint out;
  for (uint32_t m = 0; m < count; ++m) {
    WfnnTeamMember member;
    member.name = r.GetString("member name");
    member.acts_while = r.GetString("acts_while");
    member.acts_while_index = r.Get<int32_t>("acts_while index");
    out.reward_views.push_back(r.GetString("reward view"));
    std::shared_ptr<WfnnLearner> learner = WfnnLearner::Deserialize(r.GetString("member bytes"));
    member.wfnn = learner->Config();
    if (!out.learners.empty() &&
        (learner->ObservationSize() != out.learners[0]->ObservationSize() ||
         learner->ActionSize() != out.learners[0]->ActionSize())) {
      r.Fail("member " + member.name + " has other sizes than member " + out.members[0].name);
    }
    if (member.acts_while_index >= learner->ObservationSize()) {
      r.Fail("member " + member.name + "'s acts_while index is outside the observation");
    }
    out.members.push_back(std::move(member));
    out.learners.push_back(std::move(learner));
  }
  if (r.Remaining() != sizeof(uint64_t)) r.Fail("unexpected bytes before the checksum");
  return out;
}

WfnnTeamPolicy::WfnnTeamPolicy(const WfnnTeamConfig& config) : members_(config.members) {
  if (members_.empty()) throw std::invalid_argument("a WFNN team needs at least one member");
  for (const auto& m : members_) learners_.push_back(std::make_shared<WfnnLearner>(m.wfnn));
}

WfnnTeamPolicy::WfnnTeamPolicy(WfnnTeamCheckpoint checkpoint)
    : members_(std::move(checkpoint.members)), learners_(std::move(checkpoint.learners)) {
  if (members_.empty()) throw std::invalid_argument("a WFNN team needs at least one member");
}

int WfnnTeamPolicy::ObservationSize() const { return learners_[0]->ObservationSize(); }
int WfnnTeamPolicy::ActionSize() const { return learners_[0]->ActionSize(); }

unsigned WfnnTeamPolicy::Version() const {
  unsigned v = 0;
  for (const auto& l : learners_) v += l->Version();
  return v;
}

void WfnnTeamPolicy::SetExploration(bool on) {
  for (auto& l : learners_) l->SetExploration(on);
}

Matrix WfnnTeamPolicy::Act(const Matrix& observations) {
  Matrix actions(observations.rows(), ActionSize());
  const auto rows_of = RowsByMember(members_, observations);
  for (size_t m = 0; m < members_.size(); ++m) {
    if (rows_of[m].empty()) continue;
    ScatterRows(learners_[m]->Act(GatherRows(observations, rows_of[m])), rows_of[m], actions);
  }
  return actions;
}

}  // namespace pursuit::learn
