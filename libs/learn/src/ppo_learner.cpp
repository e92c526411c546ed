#include "pursuit/learn/ppo_learner.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "pursuit/learn/checkpoint_codec.hpp"
#include "pursuit/core/errors.hpp"
#include "pursuit/core/seeding.hpp"

namespace pursuit::learn {

namespace {

// The file starts with kPpoMagic and its terminating NUL.
constexpr std::size_t kPpoMagicBytes = kPpoMagic.size() + 1;
// Version 2 adds the configuration section "CONF" after the version; version 1 had none.
constexpr uint32_t kFormatVersion = 2;
constexpr uint32_t kConfiglessFormatVersion = 1;
constexpr int32_t kMaxHiddenLayers = 64;
// Refuse configurations whose networks would not fit in memory (corrupt sizes), before building.
constexpr double kMaxParameters = 1e8;
constexpr double kAdvantageStdFloor = 1e-8;

const PpoConfig& Validated(const PpoConfig& config) {
  auto problems = ValidatePpoConfig(config);
  if (!problems.empty()) throw core::ConfigError(std::move(problems));
  return config;
}

std::string Join(const std::vector<int>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + std::to_string(v[i]);
  return s + "]";
}

PpoNetworkShape ShapeOf(const PpoConfig& c) {
  PpoNetworkShape shape;
  shape.observation_size = c.observation_size;
  shape.action_size = c.action_size;
  shape.hidden_sizes = c.hidden_sizes;
  return shape;
}

}  // namespace

PpoLearner::PpoLearner(PpoConfig config)
    : config_(Validated(config)),
      nets_(ShapeOf(config_), core::EpisodeSeed(config_.seed, 0, 0)),
      adam_(nets_.ParameterCount(), config_.adam),
      normalizer_(config_.observation_size, config_.normalizer),
      buffer_(config_.observation_size, config_.action_size, config_.timesteps_per_batch),
      rng_(core::EpisodeSeed(config_.seed, 0, 1)) {
  action_low_ = Eigen::Map<const Eigen::VectorXd>(config_.action_low.data(), config_.action_size);
  action_high_ = Eigen::Map<const Eigen::VectorXd>(config_.action_high.data(), config_.action_size);
  single_x_.resize(config_.observation_size);
  grad_ = VectorF::Zero(nets_.ParameterCount());
}

void PpoLearner::CheckObservations(const Matrix& observations, const char* what) const {
  if (observations.cols() != config_.observation_size) {
    throw std::invalid_argument(std::string("PpoLearner::") + what + ": observations have " +
                                std::to_string(observations.cols()) + " columns, expected " +
                                std::to_string(config_.observation_size));
  }
}

void PpoLearner::NormalizeRows(const Matrix& observations, MatrixF& out) const {
  out.resize(config_.observation_size, observations.rows());
  for (Eigen::Index i = 0; i < observations.rows(); ++i) {
    normalizer_.NormalizeInto(observations.row(i).transpose(), out.col(i));
  }
}

void PpoLearner::ActSingle(const double* observation, double* raw_action, double* action,
                           double* log_prob, double* value) {
  const Eigen::Map<const Eigen::VectorXd> obs(observation, config_.observation_size);
  normalizer_.NormalizeInto(obs, single_x_);
  const VectorF& mean = nets_.PolicyMeanSingle(single_x_);
  const auto log_std = nets_.LogStd();
  double sq = 0.0;
  for (int j = 0; j < config_.action_size; ++j) {
    const double mu = mean[j];
    double a = mu;
    if (explore_) {
      const double noise = normal_(rng_);
      a = mu + std::exp(static_cast<double>(log_std[j])) * noise;
      sq += noise * noise;
    }
    if (raw_action != nullptr) raw_action[j] = a;
    if (action != nullptr) action[j] = std::clamp(a, action_low_[j], action_high_[j]);
  }
  if (log_prob != nullptr) {
    *log_prob =
        -0.5 * sq - 0.5 * kLog2Pi * config_.action_size - static_cast<double>(log_std.sum());
  }
  if (value != nullptr) *value = static_cast<double>(nets_.ValueSingle(single_x_));
}

PpoActResult PpoLearner::ActDetailed(const Matrix& observations) {
  CheckObservations(observations, "ActDetailed");
  const Eigen::Index n = observations.rows();
  const int k = config_.action_size;
  PpoActResult r;
  r.raw_actions.resize(n, k);
  r.actions.resize(n, k);
  r.log_probs.resize(n);
  r.values.resize(n);
  if (n == 1) {
    ActSingle(observations.data(), r.raw_actions.data(), r.actions.data(), r.log_probs.data(),
              r.values.data());
    return r;
  }
  NormalizeRows(observations, act_x_);
  const MatrixF& means = nets_.PolicyMeans(act_x_);
  const Eigen::VectorXd std_dev = nets_.LogStd().cast<double>().array().exp().matrix();
  const double constant = -0.5 * kLog2Pi * k - static_cast<double>(nets_.LogStd().sum());
  for (Eigen::Index i = 0; i < n; ++i) {
    double sq = 0.0;
    for (int j = 0; j < k; ++j) {
      double a = means(j, i);
      if (explore_) {
        const double noise = normal_(rng_);
        a += std_dev[j] * noise;
        sq += noise * noise;
      }
      r.raw_actions(i, j) = a;
      r.actions(i, j) = std::clamp(a, action_low_[j], action_high_[j]);
    }
    r.log_probs[i] = -0.5 * sq + constant;
  }
  r.values = nets_.Values(act_x_).row(0).transpose().cast<double>();
  return r;
}

Matrix PpoLearner::Act(const Matrix& observations) {
  CheckObservations(observations, "Act");
  Matrix actions(observations.rows(), config_.action_size);
  if (observations.rows() == 1) {
    ActSingle(observations.data(), nullptr, actions.data(), nullptr, nullptr);
    return actions;
  }
  return ActDetailed(observations).actions;
}

Eigen::VectorXd PpoLearner::Values(const Matrix& observations) {
  CheckObservations(observations, "Values");
  if (observations.rows() == 0) return {};
  NormalizeRows(observations, act_x_);
  return nets_.Values(act_x_).row(0).transpose().cast<double>();
}

Eigen::VectorXd PpoLearner::LogProbs(const Matrix& observations, const Matrix& raw_actions) {
  CheckObservations(observations, "LogProbs");
  if (raw_actions.rows() != observations.rows() || raw_actions.cols() != config_.action_size) {
    throw std::invalid_argument("PpoLearner::LogProbs: actions must be n x action_size");
  }
  if (observations.rows() == 0) return {};
  NormalizeRows(observations, act_x_);
  const MatrixF a = raw_actions.transpose().cast<float>();
  VectorF out(observations.rows());
  nets_.LogProbs(act_x_, a, out);
  return out.cast<double>();
}

bool PpoLearner::AddStep(const PpoStep& step) {
  buffer_.Add(step);
  return ReadyToUpdate();
}

PpoUpdateStats PpoLearner::Update() {
  const int n = buffer_.Size();
  if (n == 0) throw std::logic_error("PpoLearner::Update: no steps buffered");
  const int k = config_.action_size;
  PpoUpdateStats stats;
  stats.steps = n;
  stats.segments = static_cast<int>(buffer_.Segments().size());

  // 1. GAE with acting-time values; bootstraps use the acting-time weights and normaliser, which
  //    have not changed since the steps were taken.
  const std::vector<double> bootstrap = buffer_.BootstrapValues([&](const Eigen::VectorXd& obs) {
    normalizer_.NormalizeInto(obs, single_x_);
    return nets_.ValueSingle(single_x_);
  });
  Eigen::VectorXd adv, ret;
  buffer_.ComputeAdvantages(config_.gamma, config_.lambda, bootstrap, adv, ret);
  {
    const Eigen::Map<const Eigen::VectorXd> values(buffer_.Values().data(), n);
    const double var_ret = (ret.array() - ret.mean()).square().mean();
    const Eigen::VectorXd resid = ret - values;
    const double var_resid = (resid.array() - resid.mean()).square().mean();
    stats.explained_variance = var_ret > 0.0 ? 1.0 - var_resid / var_ret : 0.0;
    stats.mean_reward = Eigen::Map<const Eigen::VectorXd>(buffer_.Rewards().data(), n).mean();
  }
  // 2. Standardised advantages (numpy's population std).
  const double adv_mean = adv.mean();
  const double adv_std = std::sqrt((adv.array() - adv_mean).square().mean());
  adv = (adv.array() - adv_mean) / std::max(adv_std, kAdvantageStdFloor);

  // 3. Normaliser update with the batch, before optimising (Baselines: pi.ob_rms.update(ob)).
  normalizer_.Update(buffer_.Observations());

  // 4. The batch in float, normalised with the updated statistics; old log-probs and means.
  batch_x_.resize(config_.observation_size, n);
  normalizer_.NormalizeInto(buffer_.Observations(), batch_x_);
  batch_a_ = buffer_.Actions().cast<float>();
  advantages_f_ = adv.cast<float>();
  returns_f_ = ret.cast<float>();
  old_means_ = nets_.PolicyMeans(batch_x_);
  const VectorF old_log_std = nets_.LogStd();
  old_log_probs_.resize(n);
  GaussianDiagLogProbs<float>(old_means_, old_log_std, batch_a_, old_log_probs_);

  // 5. Epochs of shuffled minibatches.
  const double mult = CurrentMultiplier();
  const double clip = config_.clip_param * mult;
  const double stepsize = config_.optim_stepsize * mult;
  stats.multiplier = mult;
  stats.clip_param = clip;
  stats.stepsize = stepsize;
  const int mb = std::min(config_.optim_batch_size, n);
  const int batches = n / mb;
  permutation_.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) permutation_[static_cast<size_t>(i)] = i;
  mb_x_.resize(config_.observation_size, mb);
  mb_a_.resize(k, mb);
  mb_old_log_probs_.resize(mb);
  mb_adv_.resize(mb);
  mb_ret_.resize(mb);
  for (int epoch = 0; epoch < config_.optim_epochs; ++epoch) {
    std::shuffle(permutation_.begin(), permutation_.end(), rng_);
    for (int b = 0; b < batches; ++b) {
      for (int j = 0; j < mb; ++j) {
        const int i = permutation_[static_cast<size_t>(b * mb + j)];
        mb_x_.col(j) = batch_x_.col(i);
        mb_a_.col(j) = batch_a_.col(i);
        mb_old_log_probs_[j] = old_log_probs_[i];
        mb_adv_[j] = advantages_f_[i];
        mb_ret_[j] = returns_f_[i];
      }
      nets_.PolicyLoss(mb_x_, mb_a_, mb_old_log_probs_, mb_adv_, clip, config_.entropy_coeff,
                       &grad_);
      nets_.ValueLoss(mb_x_, mb_ret_, &grad_);
      adam_.Step(nets_.Parameters(), grad_, stepsize);
      ++stats.minibatches;
    }
  }

  // 6. Statistics over the whole batch with the new weights.
  const PpoPolicyLossTerms terms = nets_.PolicyLoss(
      batch_x_, batch_a_, old_log_probs_, advantages_f_, clip, config_.entropy_coeff, nullptr);
  stats.policy_loss = terms.surrogate;
  stats.entropy_penalty = terms.entropy_penalty;
  stats.entropy = terms.entropy;
  stats.approx_kl = terms.approx_kl;
  stats.clip_fraction = terms.clip_fraction;
  {
    const MatrixF& new_means = nets_.PolicyMeans(batch_x_);
    const VectorF new_log_std = nets_.LogStd();
    const Eigen::ArrayXf var_old = (2.0F * old_log_std.array()).exp();
    const Eigen::ArrayXf two_var_new = 2.0F * (2.0F * new_log_std.array()).exp();
    const double log_ratio = static_cast<double>((new_log_std - old_log_std).sum());
    const Eigen::ArrayXf sq = (old_means_ - new_means).array().square().rowwise().sum();
    // Sum over samples of the per-dimension KL terms, then the mean.
    const double quad =
        static_cast<double>(((static_cast<float>(n) * var_old + sq) / two_var_new).sum());
    stats.kl = log_ratio - 0.5 * k + quad / n;
  }
  stats.value_loss = nets_.ValueLoss(batch_x_, returns_f_, nullptr);

  timesteps_so_far_ += n;
  ++iterations_;
  ++version_;
  stats.iteration = iterations_;
  buffer_.Clear();
  return stats;
}

namespace {

// Magic and format version; returns the version (kConfiglessFormatVersion or kFormatVersion).
uint32_t ReadHeader(std::istream& in) {
  char magic[kPpoMagicBytes] = {};
  in.read(magic, sizeof(magic));
  if (!in || std::memcmp(magic, kPpoMagic.data(), kPpoMagicBytes) != 0) {
    throw CheckpointFormatError("PPO checkpoint: bad magic, this is not a PPO learner checkpoint");
  }
  const auto format = codec::ReadPod<uint32_t>(in, "format version");
  if (format != kFormatVersion && format != kConfiglessFormatVersion) {
    throw CheckpointFormatError("PPO checkpoint: format version " + std::to_string(format) +
                           ", this build reads version " + std::to_string(kFormatVersion) +
                           " (and version 1 into an existing learner)");
  }
  return format;
}

void WriteConfig(std::ostream& out, const PpoConfig& c) {
  codec::WriteTag(out, "CONF");
  codec::WritePod<int32_t>(out, c.observation_size);
  codec::WritePod<int32_t>(out, c.action_size);
  codec::WritePod<int32_t>(out, static_cast<int32_t>(c.hidden_sizes.size()));
  for (int h : c.hidden_sizes) codec::WritePod<int32_t>(out, h);
  auto bounds = [](const std::vector<double>& v) {
    return Eigen::VectorXd(
        Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
  };
  codec::WriteVector<double>(out, bounds(c.action_low));
  codec::WriteVector<double>(out, bounds(c.action_high));
  codec::WritePod<int32_t>(out, c.timesteps_per_batch);
  codec::WritePod<double>(out, c.clip_param);
  codec::WritePod<double>(out, c.entropy_coeff);
  codec::WritePod<int32_t>(out, c.optim_epochs);
  codec::WritePod<double>(out, c.optim_stepsize);
  codec::WritePod<int32_t>(out, c.optim_batch_size);
  codec::WritePod<double>(out, c.gamma);
  codec::WritePod<double>(out, c.lambda);
  codec::WritePod<int32_t>(out, static_cast<int32_t>(c.schedule));
  codec::WritePod<int64_t>(out, c.total_timesteps);
  codec::WritePod<uint64_t>(out, c.seed);
  codec::WritePod<double>(out, c.adam.beta1);
  codec::WritePod<double>(out, c.adam.beta2);
  codec::WritePod<double>(out, c.adam.epsilon);
  codec::WritePod<double>(out, c.normalizer.epsilon);
  codec::WritePod<double>(out, c.normalizer.min_variance);
  codec::WritePod<double>(out, c.normalizer.clip);
}

// The stored configuration, validated (ValidatePpoConfig) and with networks of a plausible size.
PpoConfig ReadConfig(std::istream& in) {
  codec::ExpectTag(in, "CONF", "configuration");
  PpoConfig c;
  c.observation_size = codec::ReadPod<int32_t>(in, "observation_size");
  c.action_size = codec::ReadPod<int32_t>(in, "action_size");
  const auto layers = codec::ReadPod<int32_t>(in, "hidden layer count");
  if (layers < 0 || layers > kMaxHiddenLayers) {
    throw CheckpointFormatError("PPO checkpoint: implausible hidden layer count " +
                           std::to_string(layers));
  }
  c.hidden_sizes.clear();
  for (int32_t i = 0; i < layers; ++i) {
    c.hidden_sizes.push_back(codec::ReadPod<int32_t>(in, "hidden_sizes"));
  }
  if (c.action_size < 0 || c.action_size > (1 << 20)) {
    throw CheckpointFormatError("PPO checkpoint: implausible action_size " +
                           std::to_string(c.action_size));
  }
  Eigen::VectorXd low, high;
  codec::ReadVector<double>(in, low, c.action_size, "action_low");
  codec::ReadVector<double>(in, high, c.action_size, "action_high");
  c.action_low.assign(low.data(), low.data() + low.size());
  c.action_high.assign(high.data(), high.data() + high.size());
  c.timesteps_per_batch = codec::ReadPod<int32_t>(in, "timesteps_per_batch");
  c.clip_param = codec::ReadPod<double>(in, "clip_param");
  c.entropy_coeff = codec::ReadPod<double>(in, "entropy_coeff");
  c.optim_epochs = codec::ReadPod<int32_t>(in, "optim_epochs");
  c.optim_stepsize = codec::ReadPod<double>(in, "optim_stepsize");
  c.optim_batch_size = codec::ReadPod<int32_t>(in, "optim_batch_size");
  c.gamma = codec::ReadPod<double>(in, "gamma");
  c.lambda = codec::ReadPod<double>(in, "lambda");
  c.schedule = static_cast<PpoSchedule>(codec::ReadPod<int32_t>(in, "schedule"));
  c.total_timesteps = codec::ReadPod<int64_t>(in, "total_timesteps");
  c.seed = codec::ReadPod<uint64_t>(in, "seed");
  c.adam.beta1 = codec::ReadPod<double>(in, "adam.beta1");
  c.adam.beta2 = codec::ReadPod<double>(in, "adam.beta2");
  c.adam.epsilon = codec::ReadPod<double>(in, "adam.epsilon");
  c.normalizer.epsilon = codec::ReadPod<double>(in, "normalizer.epsilon");
  c.normalizer.min_variance = codec::ReadPod<double>(in, "normalizer.min_variance");
  c.normalizer.clip = codec::ReadPod<double>(in, "normalizer.clip");

  const auto problems = ValidatePpoConfig(c);
  if (!problems.empty()) {
    std::string message = "PPO checkpoint: invalid stored configuration:";
    for (const auto& p : problems) message += " " + p + ";";
    message.pop_back();
    throw CheckpointFormatError(message);
  }
  // Policy and value networks: every layer's weights and biases, twice, plus the log-stds.
  double parameters = c.action_size;
  int in_size = c.observation_size;
  for (int h : c.hidden_sizes) {
    parameters += 2.0 * (static_cast<double>(in_size) * h + h);
    in_size = h;
  }
  parameters += static_cast<double>(in_size) * c.action_size + c.action_size + in_size + 1.0;
  if (parameters > kMaxParameters) {
    throw CheckpointFormatError("PPO checkpoint: implausible network size (" +
                           std::to_string(c.observation_size) + " observations, hidden " +
                           Join(c.hidden_sizes) + ", " + std::to_string(c.action_size) +
                           " actions): corrupt file?");
  }
  return c;
}

// Each size field of `stored` that differs from `mine`, or empty.
std::string SizeDifferences(const PpoConfig& stored, const PpoConfig& mine) {
  std::string out;
  auto add = [&](const std::string& field, const std::string& theirs, const std::string& ours) {
    if (theirs == ours) return;
    if (!out.empty()) out += "; ";
    out += field + " " + theirs + " (this learner: " + ours + ")";
  };
  add("observation_size", std::to_string(stored.observation_size),
      std::to_string(mine.observation_size));
  add("action_size", std::to_string(stored.action_size), std::to_string(mine.action_size));
  add("hidden_sizes", Join(stored.hidden_sizes), Join(mine.hidden_sizes));
  return out;
}

}  // namespace

void PpoLearner::Serialize(std::ostream& out) const {
  out.write(kPpoMagic.data(), kPpoMagicBytes);
  codec::WritePod<uint32_t>(out, kFormatVersion);
  WriteConfig(out, config_);
  nets_.Serialize(out);
  adam_.Serialize(out);
  normalizer_.Serialize(out);
  std::ostringstream rng_text;
  rng_text << rng_ << ' ' << normal_;
  codec::WriteTag(out, "CNTR");
  codec::WriteString(out, rng_text.str());
  codec::WritePod<int64_t>(out, timesteps_so_far_);
  codec::WritePod<int64_t>(out, iterations_);
  codec::WritePod<uint32_t>(out, version_);
  codec::WriteTag(out, "END.");
  if (!out) throw std::runtime_error("PPO checkpoint: write failed");
}

void PpoLearner::Deserialize(std::istream& in) {
  if (ReadHeader(in) == kFormatVersion) {
    const PpoConfig stored = ReadConfig(in);
    const std::string differences = SizeDifferences(stored, config_);
    if (!differences.empty()) {
      throw CheckpointFormatError("PPO checkpoint: stored configuration differs from this learner's: " +
                             differences);
    }
  }
  ReadState(in);
}

std::unique_ptr<PpoLearner> PpoLearner::Load(std::istream& in) {
  if (ReadHeader(in) != kFormatVersion) {
    throw CheckpointFormatError("PPO checkpoint: format version " + std::to_string(kConfiglessFormatVersion) +
        " stores no configuration; Deserialize it into a learner built with its configuration");
  }
  auto learner = std::make_unique<PpoLearner>(ReadConfig(in));
  learner->ReadState(in);
  return learner;
}

void PpoLearner::ReadState(std::istream& in) {
  // Read into copies so that a failure leaves this learner as it was.
  PpoNetworks nets = nets_;
  AdamF adam = adam_;
  RunningMeanStd normalizer = normalizer_;
  nets.Deserialize(in);
  adam.Deserialize(in);
  normalizer.Deserialize(in);
  codec::ExpectTag(in, "CNTR", "counters");
  std::istringstream rng_text(codec::ReadString(in, "random generator state"));
  std::mt19937_64 rng;
  std::normal_distribution<double> normal;
  rng_text >> rng >> normal;
  if (!rng_text) throw CheckpointFormatError("PPO checkpoint: unreadable random generator state");
  const auto timesteps = codec::ReadPod<int64_t>(in, "timesteps so far");
  const auto iterations = codec::ReadPod<int64_t>(in, "iterations");
  const auto version = codec::ReadPod<uint32_t>(in, "version");
  codec::ExpectTag(in, "END.", "end of checkpoint");
  nets_ = std::move(nets);
  adam_ = std::move(adam);
  normalizer_ = std::move(normalizer);
  rng_ = rng;
  normal_ = normal;
  timesteps_so_far_ = timesteps;
  iterations_ = iterations;
  version_ = version;
}

}  // namespace pursuit::learn
