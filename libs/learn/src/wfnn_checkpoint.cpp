// WfnnLearner::Serialize / Deserialize: the checkpoint format documented in wfnn.hpp.

#include <cmath>
#include <cstring>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "pursuit/core/errors.hpp"
#include "pursuit/learn/wfnn.hpp"
#include "pursuit/learn/checkpoint_codec.hpp"

namespace pursuit::learn {

namespace {

using codec::ByteReader;
using codec::ByteWriter;

constexpr std::size_t kMagicSize = kWfnnMagic.size();
// Format 1 ended the config at its seed: plain SGD, no TD-error clipping.
constexpr uint32_t kFormatBeforeOptimizer = 1;
// Format 2 ended it at td_error_clip: no double Q-learning.
constexpr uint32_t kFormatBeforeDoubleQ = 2;

void PutVector(ByteWriter& w, const std::vector<double>& v) {
  w.Put<uint32_t>(static_cast<uint32_t>(v.size()));
  for (const double x : v) w.Put<double>(x);
}

std::vector<double> GetVector(ByteReader& r, const char* what) {
  const auto n = r.Get<uint32_t>(what);
  if (n > r.Remaining() / sizeof(double)) r.Fail(std::string("truncated data reading ") + what);
  std::vector<double> v(n);
  for (auto& x : v) x = r.Get<double>(what);
  return v;
}

// A choice the config stores by name (update, optimizer), read back with its YAML parser; an
// unknown name fails the checkpoint, naming the field and the accepted values.
template <typename Parse>
auto GetName(ByteReader& r, const char* what, Parse parse) {
  const std::string name = r.GetString(what);
  try {
    return parse(name);
  } catch (const core::UsageError& e) {
    r.Fail(std::string(what) + ": " + e.what());
  }
}

void PutConfig(ByteWriter& w, const WfnnConfig& c) {
  w.Put<int32_t>(c.state_size);
  w.Put<int32_t>(c.action_size);
  PutVector(w, c.action_low);
  PutVector(w, c.action_high);
  PutVector(w, c.state_offset);
  PutVector(w, c.state_scale);
  w.Put<int32_t>(c.wires);
  w.Put<int32_t>(c.hidden);
  w.Put<double>(c.learning_rate);
  w.Put<double>(c.gamma);
  w.Put<double>(c.smoothing);
  w.Put<double>(c.epsilon);
  w.PutString(WfnnUpdateName(c.update));
  w.Put<double>(c.advantage_k_per_second);
  w.Put<double>(c.control_period_s);
  w.Put<double>(c.exploration_std);
  w.Put<int32_t>(c.replay_capacity);
  w.Put<int32_t>(c.publish_every);
  w.Put<int32_t>(c.target_sync_every);
  w.Put<uint64_t>(c.seed);
  w.PutString(WfnnOptimizerName(c.optimizer));
  w.Put<double>(c.td_error_clip);
  w.Put<uint8_t>(c.double_q ? 1 : 0);
}

WfnnConfig GetConfig(ByteReader& r, uint32_t version) {
  WfnnConfig c;
  c.state_size = r.Get<int32_t>("config.state_size");
  c.action_size = r.Get<int32_t>("config.action_size");
  c.action_low = GetVector(r, "config.action_low");
  c.action_high = GetVector(r, "config.action_high");
  c.state_offset = GetVector(r, "config.state_offset");
  c.state_scale = GetVector(r, "config.state_scale");
  c.wires = r.Get<int32_t>("config.wires");
  c.hidden = r.Get<int32_t>("config.hidden");
  c.learning_rate = r.Get<double>("config.learning_rate");
  c.gamma = r.Get<double>("config.gamma");
  c.smoothing = r.Get<double>("config.smoothing");
  c.epsilon = r.Get<double>("config.epsilon");
  c.update = GetName(r, "config.update", ParseWfnnUpdate);
  c.advantage_k_per_second = r.Get<double>("config.advantage_k_per_second");
  c.control_period_s = r.Get<double>("config.control_period_s");
  c.exploration_std = r.Get<double>("config.exploration_std");
  c.replay_capacity = r.Get<int32_t>("config.replay_capacity");
  c.publish_every = r.Get<int32_t>("config.publish_every");
  c.target_sync_every = r.Get<int32_t>("config.target_sync_every");
  c.seed = r.Get<uint64_t>("config.seed");
  if (version == kFormatBeforeOptimizer) return c;
  c.optimizer = GetName(r, "config.optimizer", ParseWfnnOptimizer);
  c.td_error_clip = r.Get<double>("config.td_error_clip");
  if (version == kFormatBeforeDoubleQ) return c;
  const auto double_q = r.Get<uint8_t>("config.double_q");
  if (double_q > 1) r.Fail("config.double_q is " + std::to_string(double_q) + ", expected 0 or 1");
  c.double_q = double_q == 1;
  return c;
}

void PutNetwork(ByteWriter& w, const Mlp& net) {
  w.Put<int32_t>(net.Inputs());
  w.Put<int32_t>(net.Hidden());
  w.Put<int32_t>(net.Outputs());
  const Eigen::VectorXd p = net.Parameters();
  w.Put<uint64_t>(static_cast<uint64_t>(p.size()));
  for (Eigen::Index i = 0; i < p.size(); ++i) w.Put<double>(p[i]);
}

Mlp GetNetwork(ByteReader& r, const char* what, const WfnnQFunction& q, int hidden) {
  const auto inputs = r.Get<int32_t>(what);
  const auto hid = r.Get<int32_t>(what);
  const auto outputs = r.Get<int32_t>(what);
  if (inputs != q.StateSize() || hid != hidden || outputs != q.OutputSize()) {
    r.Fail(std::string(what) + " is " + std::to_string(inputs) + "-" + std::to_string(hid) + "-" +
           std::to_string(outputs) + ", the config needs " + std::to_string(q.StateSize()) + "-" +
           std::to_string(hidden) + "-" + std::to_string(q.OutputSize()));
  }
  Mlp net(inputs, hid, outputs);
  const auto count = r.Get<uint64_t>(what);
  if (count != static_cast<uint64_t>(net.ParameterCount())) {
    r.Fail(std::string(what) + " has " + std::to_string(count) + " parameters, expected " +
           std::to_string(net.ParameterCount()));
  }
  Eigen::VectorXd p(net.ParameterCount());
  for (Eigen::Index i = 0; i < p.size(); ++i) p[i] = r.Get<double>(what);
  net.SetParameters(p);
  return net;
}

void PutDoubles(ByteWriter& w, const Eigen::VectorXd& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) w.Put<double>(v[i]);
}

Eigen::VectorXd GetDoubles(ByteReader& r, int n, const char* what) {
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = r.Get<double>(what);
  return v;
}

template <typename Rng>
std::string RngText(const Rng& rng) {
  std::ostringstream os;
  os << rng;
  return os.str();
}

std::mt19937_64 RngFromText(ByteReader& r, const std::string& text, const char* what) {
  std::istringstream is(text);
  std::mt19937_64 rng;
  is >> rng;
  if (is.fail()) r.Fail(std::string(what) + " is not a std::mt19937_64 state");
  return rng;
}

}  // namespace

std::string WfnnLearner::Serialize() const {
  // Lock order (everywhere): learn, replay, act, snapshot.
  std::scoped_lock lock(learn_mutex_, replay_mutex_, act_mutex_, snapshot_mutex_);
  ByteWriter w;
  w.PutRaw(kWfnnMagic);
  w.Put<uint32_t>(kWfnnFormatVersion);
  const std::size_t size_at = w.Bytes().size();
  w.Put<uint64_t>(0);  // total size, patched below
  w.PutString(kWfnnAlgorithm);
  w.Put<int32_t>(config_.state_size);
  w.Put<int32_t>(config_.action_size);
  PutConfig(w, config_);
  PutNetwork(w, learner_net_);
  PutNetwork(w, *acting_);
  PutNetwork(w, target_net_);
  w.Put<uint32_t>(version_.load());
  w.PutString(WfnnOptimizerName(config_.optimizer));
  if (config_.optimizer == WfnnOptimizer::kAdam) {
    w.Put<uint64_t>(static_cast<uint64_t>(1 + 2 * adam_.Size()));
    w.Put<double>(static_cast<double>(adam_.StepCount()));
    PutDoubles(w, adam_.FirstMoment());
    PutDoubles(w, adam_.SecondMoment());
  } else {
    w.Put<uint64_t>(0);  // plain SGD keeps no optimiser state
  }
  w.Put<uint64_t>(updates_);
  w.Put<int32_t>(since_publish_);
  w.Put<uint64_t>(rejected_);
  w.PutString(RngText(train_rng_));
  w.PutString(RngText(act_rng_));
  w.Put<uint8_t>(exploration_.load() ? 1 : 0);
  w.Put<uint64_t>(replay_.Capacity());
  w.Put<uint64_t>(replay_.NextSlot());
  w.Put<uint64_t>(replay_.Size());
  for (std::size_t i = 0; i < replay_.Size(); ++i) {
    const ReplayTransition& t = replay_.Slot(i);
    PutDoubles(w, t.observation);
    PutDoubles(w, t.action);
    w.Put<double>(t.reward);
    PutDoubles(w, t.next_observation);
    w.Put<uint8_t>(t.terminated ? 1 : 0);
  }
  std::string& bytes = w.Bytes();
  const uint64_t total = bytes.size() + sizeof(uint64_t);
  std::memcpy(bytes.data() + size_at, &total, sizeof(total));
  w.Put<uint64_t>(codec::Fnv1a64(bytes));
  return std::move(w.Bytes());
}

std::unique_ptr<WfnnLearner> WfnnLearner::Deserialize(const std::string& bytes) {
  ByteReader r(bytes, "wfnn checkpoint");
  if (bytes.size() < kMagicSize || bytes.compare(0, kMagicSize, kWfnnMagic) != 0) {
    r.Fail("not a WFNN checkpoint (does not start with the magic '" + std::string(kWfnnMagic) +
           "')");
  }
  r.GetRaw(kMagicSize, "magic");
  const auto version = r.Get<uint32_t>("format version");
  if (version != kWfnnFormatVersion && version != kFormatBeforeDoubleQ &&
      version != kFormatBeforeOptimizer) {
    r.Fail("format version " + std::to_string(version) + " is not supported (this build reads " +
           std::to_string(kFormatBeforeOptimizer) + " to " + std::to_string(kWfnnFormatVersion) +
           ")");
  }
  const auto total = r.Get<uint64_t>("total size");
  if (total != bytes.size()) {
    r.Fail(std::string(total > bytes.size() ? "truncated" : "trailing bytes") +
           ": the header says " + std::to_string(total) + " bytes, got " +
           std::to_string(bytes.size()));
  }
  uint64_t stored_hash = 0;
  std::memcpy(&stored_hash, bytes.data() + bytes.size() - sizeof(uint64_t), sizeof(uint64_t));
  const std::string_view body(bytes.data(), bytes.size() - sizeof(uint64_t));
  const std::string algorithm = r.GetString("algorithm");
  if (algorithm != kWfnnAlgorithm) {
    r.Fail("algorithm is '" + algorithm + "', expected '" + std::string(kWfnnAlgorithm) + "'");
  }
  if (codec::Fnv1a64(body) != stored_hash) r.Fail("checksum mismatch: the data is corrupt");

  const auto state_size = r.Get<int32_t>("state size");
  const auto action_size = r.Get<int32_t>("action size");
  const WfnnConfig config = GetConfig(r, version);
  if (config.state_size != state_size || config.action_size != action_size) {
    r.Fail("header sizes " + std::to_string(state_size) + "/" + std::to_string(action_size) +
           " disagree with the config's " + std::to_string(config.state_size) + "/" +
           std::to_string(config.action_size));
  }
  auto problems = ValidateWfnnConfig(config);
  if (!problems.empty()) r.Fail("invalid config: " + core::JoinNames(problems));

  auto learner = std::make_unique<WfnnLearner>(config);
  learner->learner_net_ = GetNetwork(r, "learner network", learner->q_, config.hidden);
  learner->acting_ =
      std::make_shared<const Mlp>(GetNetwork(r, "acting network", learner->q_, config.hidden));
  learner->target_net_ = GetNetwork(r, "target network", learner->q_, config.hidden);
  learner->version_.store(r.Get<uint32_t>("acting version"));
  const std::string optimiser = r.GetString("optimiser");
  if (optimiser != WfnnOptimizerName(config.optimizer)) {
    r.Fail("optimiser is '" + optimiser + "', the config's is '" +
           WfnnOptimizerName(config.optimizer) + "'");
  }
  const auto optimiser_state = r.Get<uint64_t>("optimiser state size");
  if (config.optimizer == WfnnOptimizer::kSgd) {
    if (optimiser_state != 0)
      r.Fail("plain SGD has no optimiser state, found " + std::to_string(optimiser_state) +
             " values");
  } else {
    const auto parameters = learner->learner_net_.ParameterCount();
    if (optimiser_state != static_cast<uint64_t>(1 + 2 * parameters)) {
      r.Fail("adam state has " + std::to_string(optimiser_state) + " values, expected " +
             std::to_string(1 + 2 * parameters) + " (step count, m and v per parameter)");
    }
    const double steps = r.Get<double>("adam step count");
    const Eigen::VectorXd m = GetDoubles(r, static_cast<int>(parameters), "adam m");
    const Eigen::VectorXd v = GetDoubles(r, static_cast<int>(parameters), "adam v");
    try {
      learner->adam_.Restore(static_cast<int64_t>(steps), m, v);
    } catch (const std::invalid_argument& e) {
      r.Fail(std::string("adam state: ") + e.what());
    }
  }
  learner->updates_ = r.Get<uint64_t>("update count");
  learner->since_publish_ = r.Get<int32_t>("updates since publish");
  if (learner->since_publish_ < 0 || learner->since_publish_ >= config.publish_every) {
    r.Fail("updates since publish " + std::to_string(learner->since_publish_) +
           " is outside [0, publish_every = " + std::to_string(config.publish_every) + ")");
  }
  learner->rejected_ = r.Get<uint64_t>("rejected transitions");
  learner->train_rng_ = RngFromText(r, r.GetString("train RNG"), "train RNG");
  learner->act_rng_ = RngFromText(r, r.GetString("exploration RNG"), "exploration RNG");
  learner->exploration_.store(r.Get<uint8_t>("exploration flag") != 0);
  const auto capacity = r.Get<uint64_t>("replay capacity");
  const auto next_slot = r.Get<uint64_t>("replay next slot");
  const auto size = r.Get<uint64_t>("replay size");
  if (capacity != static_cast<uint64_t>(config.replay_capacity) || size > capacity) {
    r.Fail("replay of " + std::to_string(size) + " transitions and capacity " +
           std::to_string(capacity) + " does not fit the config's capacity " +
           std::to_string(config.replay_capacity));
  }
  const std::size_t per_transition =
      sizeof(double) * (2 * static_cast<std::size_t>(state_size) + action_size + 1) + 1;
  if (size > r.Remaining() / per_transition) r.Fail("truncated data reading the replay buffer");
  std::vector<ReplayTransition> slots(size);
  for (auto& t : slots) {
    t.observation = GetDoubles(r, state_size, "replay observation");
    t.action = GetDoubles(r, action_size, "replay action");
    t.reward = r.Get<double>("replay reward");
    t.next_observation = GetDoubles(r, state_size, "replay next observation");
    t.terminated = r.Get<uint8_t>("replay terminated flag") != 0;
  }
  try {
    learner->replay_ = ReplayBuffer::FromSlots(capacity, next_slot, std::move(slots));
  } catch (const std::invalid_argument& e) {
    r.Fail(e.what());
  }
  if (r.Remaining() != sizeof(uint64_t)) r.Fail("unexpected bytes before the checksum");
  return learner;
}

}  // namespace pursuit::learn
