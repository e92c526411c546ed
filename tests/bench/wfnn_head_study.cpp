// WFNN on the active head, in-process and deterministic: the training loop of `pursuit train`
// with train.sync_replay for a head-*-wfnn experiment (same scenarios, episode seeds,
// observation, reward, learner config and exploration noise keyed by episode and step), with
// the replay paid in-line after each batch of episodes. One seed gives one result, the one
// `pursuit train` gives with that seed (every eval_curve point and probe equal), so learner
// settings can be compared without the services.
//
//   build/bin/pursuit_wfnn_head_study [--experiment deploy/experiments/head-swing-wfnn.yaml]
//       [--set learner.wfnn.gamma=0.8 ...] [--seeds 1,2,3] [--eval-every 8]
//       [--eval-episodes 6] [--eval-scenario head/swing] [--trace-csv trace.csv]
//       [--baseline tpm|proportional|linear:C_THETA,C_THETA_DOT,C_X,C_DX]
//       [--q-check linear:C_THETA,C_THETA_DOT,C_X,C_DX]
//
// Per seed: every --eval-every training episodes the greedy policy (exploration off) runs
// --eval-episodes on the evaluation scenario with the evaluation seeds `pursuit train` uses;
// printed per point: steps of experience, lag, position bias/std, success, settle time and the
// mean reward per step. At the end of each seed: the first point whose lag is within one control
// period with every episode tracked (success 1), the joint-position probe's fit (seed 000
// Fig. 11), wall time. --baseline evaluates a hand-coded controller on the same episodes instead
// of training ("linear": action =
// C_THETA theta + C_THETA_DOT theta_dot + C_X atan(x / f) + C_DX dx / f, rad/s). --q-check
// compares, after training, the learned Q with the discounted returns actually earned, on the
// greedy policy's own episodes and on those of a reference controller: a Q that is right about
// its own policy but undervalues a better controller's states and actions has settled on its
// policy's fixed point.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "pursuit/core/clock.hpp"
#include "pursuit/core/errors.hpp"
#include "pursuit/core/seeding.hpp"
#include "pursuit/robots/head/head_metrics.hpp"
#include "pursuit/robots/head/summary.hpp"
#include "pursuit/robots/head/head_controllers.hpp"
#include "pursuit/robots/head/head_robot.hpp"
#include "pursuit/learn/wfnn.hpp"
#include "pursuit/learn/wfnn_q_function.hpp"
#include "pursuit/robots/head/head_features.hpp"
#include "pursuit/services/convert.hpp"
#include "pursuit/services/experiment.hpp"
#include "pursuit/robots/head/head_probe.hpp"
#include "pursuit/robots/head/head_scenario.hpp"
#include "pursuit/robots/head/head_env.hpp"

namespace {

using namespace pursuit;

double AsFloat(double v) { return static_cast<double>(static_cast<float>(v)); }

// What the perception service publishes: proprioception and image features, as floats.
Eigen::VectorXd Observe(const sim::HeadEnv& env, perception::HeadFeatureExtractor& features) {
  const auto& r = env.Reading();
  const auto f = features.Process(r.image);
  Eigen::VectorXd obs(learn::kHeadObservationSize);
  obs << AsFloat(r.proprioception[0]), AsFloat(r.proprioception[1]), AsFloat(f.x_px),
      AsFloat(f.dx_pxps), f.visible ? 1.0 : 0.0;
  return obs;
}

struct Episode {
  std::unique_ptr<sim::HeadEnv> env;
  perception::HeadFeatureExtractor features{perception::HeadFeatureConfig{}};
  Eigen::VectorXd obs;
  bool active = false;
  eval::HeadTrace trace;
  std::vector<learn::ReplayTransition> transitions;
};

// Runs one episode per seed side by side, stepping them in turn, each action from `policy`;
// returns the episodes (transitions and traces) in seed order. With `learner` and `episode_ids`
// the learner acts with its exploration noise keyed by (episode id, step), as the learner service
// does for `pursuit train`.
std::vector<Episode> RunEpisodes(const sim::HeadScenarioConfig& config,
                                 const std::vector<uint64_t>& seeds, learn::Policy& policy,
                                 learn::WfnnLearner* learner = nullptr,
                                 const std::vector<uint64_t>& episode_ids = {}) {
  std::vector<Episode> episodes(seeds.size());
  for (size_t i = 0; i < seeds.size(); ++i) {
    auto& e = episodes[i];
    e.env = std::make_unique<sim::HeadEnv>(config);
    e.env->Reset(seeds[i]);
    e.features.Reset();
    e.obs = Observe(*e.env, e.features);
    e.active = true;
    e.trace.dt = e.env->ControlPeriod();
  }
  for (bool any = true; any;) {
    any = false;
    for (size_t i = 0; i < episodes.size(); ++i) {
      auto& e = episodes[i];
      if (!e.active) continue;
      any = true;
      const auto step = static_cast<uint32_t>(e.transitions.size());
      const learn::Matrix row = e.obs.transpose();
      const learn::Matrix act = learner != nullptr ? learner->Act(row, {{episode_ids[i], step}})
                                                   : policy.Act(row);
      const double a = AsFloat(act(0, 0));
      const auto out = e.env->Step(std::vector<double>{a});
      const Eigen::VectorXd next = Observe(*e.env, e.features);
      e.transitions.push_back(
          {e.obs, Eigen::VectorXd::Constant(1, a), out.reward, next, out.terminated});
      auto& t = e.trace;  // as services::MakeHeadTrace: step k is the state after action k
      t.joint_angle.push_back(next[0]);
      t.joint_velocity.push_back(next[1]);
      t.x_px.push_back(next[2]);
      t.dx_pxps.push_back(next[3]);
      t.visible.push_back(next[4] > 0.5 ? 1 : 0);
      t.action.push_back(a);
      const sim::NamedValues truth = e.env->GroundTruth();
      t.target_bearing.push_back(coord::Lookup(truth, "target_bearing_rad", 0.0));
      t.true_x_px.push_back(coord::Lookup(truth, "target_x_px", 0.0));
      t.in_view.push_back(coord::Lookup(truth, "in_view", 0.0) > 0.5 ? 1 : 0);
      e.obs = next;
      if (out.terminated || out.truncated) e.active = false;
    }
  }
  return episodes;
}

// A linear controller of the head's state, for comparing learned controllers with the best
// simple predictive one (its theta coefficient is an implicit pendulum model).
class LinearHeadController final : public learn::Policy {
 public:
  LinearHeadController(std::vector<double> c, double focal_px) : c_(std::move(c)), f_(focal_px) {}
  std::string Name() const override { return "linear"; }
  int ObservationSize() const override { return learn::kHeadObservationSize; }
  int ActionSize() const override { return 1; }
  learn::Matrix Act(const learn::Matrix& obs) override {
    learn::Matrix a(obs.rows(), 1);
    for (Eigen::Index i = 0; i < obs.rows(); ++i) {
      const double v = c_[0] * obs(i, 0) + c_[1] * obs(i, 1) + c_[2] * std::atan(obs(i, 2) / f_) +
                       c_[3] * obs(i, 3) / f_;
      a(i, 0) = std::clamp(v, -2.0, 2.0);
    }
    return a;
  }

 private:
  std::vector<double> c_;
  double f_;
};

std::unique_ptr<learn::Policy> MakeBaseline(const std::string& spec,
                                            const sim::HeadScenarioConfig& scenario) {
  if (spec.rfind("linear:", 0) != 0) return robots::head::MakeHeadBaseline(spec, scenario);
  std::vector<double> c;
  std::stringstream in(spec.substr(7));
  for (std::string item; std::getline(in, item, ',');) c.push_back(std::stod(item));
  if (c.size() != 4) {
    throw core::UsageError("--baseline " + spec + ": linear takes 4 coefficients " +
                           "(theta, theta_dot, x, dx), e.g. linear:-0.41,0.96,1.29,0.48");
  }
  return std::make_unique<LinearHeadController>(
      c, robots::head::HeadCalibration(scenario).focal_px);
}

struct Evaluation {
  eval::ScenarioSummary summary;
  double mean_reward = 0.0;  // per step
  double Metric(const std::string& name) const {
    for (const auto& [k, v] : summary.metrics) {
      if (k == name) return v;
    }
    return std::nan("");
  }
};

void WriteTraces(const std::vector<Episode>& episodes, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write the trace file");
  out << "episode,step,target_bearing,joint_angle,joint_velocity,x_px,dx_pxps,true_x_px,action\n";
  for (size_t e = 0; e < episodes.size(); ++e) {
    const auto& t = episodes[e].trace;
    for (size_t k = 0; k < t.action.size(); ++k) {
      out << e << ',' << k << ',' << t.target_bearing[k] << ',' << t.joint_angle[k] << ','
          << t.joint_velocity[k] << ',' << t.x_px[k] << ',' << t.dx_pxps[k] << ','
          << t.true_x_px[k] << ',' << t.action[k] << '\n';
    }
  }
}

Evaluation Evaluate(learn::Policy& policy, const sim::HeadScenarioConfig& config, int episodes,
                    uint64_t eval_seed, const std::string& trace_csv) {
  std::vector<uint64_t> seeds;
  for (int e = 0; e < episodes; ++e) seeds.push_back(core::EpisodeSeed(eval_seed, e));
  const auto run = RunEpisodes(config, seeds, policy);
  std::vector<eval::HeadMetrics> metrics;
  Evaluation out;
  long steps = 0;
  for (const auto& e : run) {
    metrics.push_back(eval::ComputeHeadMetrics(e.trace));
    for (const auto& t : e.transitions) out.mean_reward += t.reward;
    steps += static_cast<long>(e.transitions.size());
  }
  out.mean_reward /= static_cast<double>(std::max(1L, steps));
  out.summary = eval::SummariseHead({metrics});
  if (!trace_csv.empty()) WriteTraces(run, trace_csv);
  return out;
}

void PrintHeader() {
  std::printf("  %6s %7s %9s %8s %7s %7s %8s\n", "steps", "lag_s", "bias_px", "std_px", "success",
              "settle", "reward");
}

void PrintPoint(long steps, const Evaluation& e) {
  std::printf("  %6ld %7.3f %9.1f %8.1f %7.2f %7.2f %8.4f\n", steps, e.Metric("lag_s"),
              e.Metric("position_bias_px"), e.Metric("position_std_px"), e.summary.success_mean,
              e.Metric("settle_s"), e.mean_reward);
}

std::string Stats(std::vector<double> v) {
  if (v.empty()) return "-";
  std::sort(v.begin(), v.end());
  double mean = 0.0;
  for (double x : v) mean += x / static_cast<double>(v.size());
  char buf[128];
  std::snprintf(buf, sizeof buf, "mean %.3f, median %.3f, min %.3f, max %.3f", mean,
                v[v.size() / 2], v.front(), v.back());
  return buf;
}

// --q-check: the learned Q against the discounted return G_t each step earned, averaged over the
// steps that have 45 steps after them (gamma^45 < 0.01 for gamma 0.9, so G_t is nearly the whole
// return), on `policy`'s episodes.
void PrintQCheck(const char* label, learn::Policy& policy, const learn::WfnnLearner& wfnn,
                 const learn::WfnnConfig& config, const sim::HeadScenarioConfig& scenario,
                 const std::vector<uint64_t>& seeds) {
  constexpr size_t kTail = 45;
  const learn::WfnnQFunction q(config);
  const learn::Mlp net = wfnn.LearnerNetwork();
  double returns = 0.0, taken = 0.0, best = 0.0;
  long n = 0;
  for (const auto& e : RunEpisodes(scenario, seeds, policy)) {
    const auto& steps = e.transitions;
    for (size_t t = 0; t + kTail < steps.size(); ++t) {
      double g = 0.0, discount = 1.0;
      for (size_t k = t; k < steps.size(); ++k, discount *= config.gamma) {
        g += discount * steps[k].reward;
      }
      returns += g;
      taken += q.Value(net, steps[t].observation, steps[t].action);
      best += q.BestValues(net, steps[t].observation.transpose())[0];
      ++n;
    }
  }
  const double count = static_cast<double>(std::max(1L, n));
  std::printf("  Q check on %s's episodes: return earned %.3f, Q(s, its action) %.3f, "
              "max_u Q(s, u) %.3f (%ld steps)\n",
              label, returns / count, taken / count, best / count, n);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"WFNN on the active head, in-process with in-line replay (deterministic per seed)"};
  std::string experiment_file = "deploy/experiments/head-swing-wfnn.yaml";
  std::vector<std::string> overrides;
  std::vector<uint64_t> seeds;
  int eval_every = 8;
  int eval_episodes = 0;
  std::string eval_scenario = "head/swing";
  std::string trace_csv;
  std::string baseline;
  std::string q_check;
  app.add_option("--experiment", experiment_file, "head-*-wfnn experiment YAML")
      ->check(CLI::ExistingFile);
  app.add_option("--set", overrides, "KEY=VALUE override, as for pursuit train");
  app.add_option("--seeds", seeds, "run seeds, comma-separated (default: the experiment's)")
      ->delimiter(',');
  app.add_option("--eval-every", eval_every, "training episodes between evaluations")
      ->check(CLI::PositiveNumber);
  app.add_option("--eval-episodes", eval_episodes,
                 "episodes per evaluation (default: the experiment's eval.episodes)");
  app.add_option("--eval-scenario", eval_scenario, "scenario the greedy policy is evaluated on");
  app.add_option("--trace-csv", trace_csv, "write the last seed's final evaluation traces here");
  app.add_option("--baseline", baseline,
                 "evaluate tpm, proportional or linear:C_THETA,C_THETA_DOT,C_X,C_DX instead of "
                 "training");
  app.add_option("--q-check", q_check,
                 "after training, compare Q with the returns earned by the greedy policy and by "
                 "this reference controller (tpm, proportional or linear:...)");
  CLI11_PARSE(app, argc, argv);

  try {
    const auto experiment = services::LoadExperiment(experiment_file, overrides);
    if (experiment.train.behaviour != "wfnn") {
      throw core::UsageError(experiment_file + ": train.behaviour is " +
                             experiment.train.behaviour + "; this study trains wfnn");
    }
    if (seeds.empty()) seeds.push_back(experiment.seed);
    if (eval_episodes <= 0) eval_episodes = experiment.eval.episodes;
    const auto scenario = [&](const std::string& name) {
      return robots::head::BuildHeadScenario(name, services::ScenarioOverrides(experiment, name),
                                         experiment_file);
    };
    const auto train_config = scenario(experiment.train.scenario);
    const auto eval_config = scenario(eval_scenario);
    const auto swing_config = scenario("head/swing");  // the probe's models
    const double period = 1.0 / train_config.control_hz;

    if (!baseline.empty()) {
      auto policy = MakeBaseline(baseline, eval_config);
      std::vector<double> lags;
      for (const uint64_t seed : seeds) {
        std::printf("%s on %s, seed %llu\n", baseline.c_str(), eval_scenario.c_str(),
                    static_cast<unsigned long long>(seed));
        PrintHeader();
        const auto e = Evaluate(*policy, eval_config, eval_episodes, core::Mix64(seed + 1),
                                seed == seeds.back() ? trace_csv : "");
        PrintPoint(0, e);
        lags.push_back(e.Metric("lag_s"));
      }
      std::printf("lag over %zu seeds: %s s\n", lags.size(), Stats(lags).c_str());
      return 0;
    }

    const int batch = experiment.train.episodes_per_batch;
    std::printf("%s: %d episodes in batches of %d, replay ratio %.3g, eval %d x %s every %d\n",
                experiment.name.c_str(), experiment.train.episodes, batch,
                experiment.learner.replay_ratio, eval_episodes, eval_scenario.c_str(), eval_every);
    std::vector<double> final_lags;
    std::vector<double> final_rewards;
    for (const uint64_t seed : seeds) {
      auto config = experiment.learner.wfnn;
      config.seed = seed;
      learn::WfnnLearner wfnn(config);
      const uint64_t eval_seed = core::Mix64(seed + 1);  // as `pursuit train` asks the evaluator
      const core::Stopwatch watch;
      long steps = 0;
      double owed = 0.0;
      long first_within = -1;
      Evaluation last;
      std::printf("seed %llu\n", static_cast<unsigned long long>(seed));
      PrintHeader();
      for (int done = 0; done < experiment.train.episodes;) {
        std::vector<uint64_t> batch_seeds;
        std::vector<uint64_t> batch_ids;
        for (int k = 0; k < batch && done < experiment.train.episodes; ++k, ++done) {
          batch_seeds.push_back(core::EpisodeSeed(seed, static_cast<uint64_t>(done)));
          batch_ids.push_back(static_cast<uint64_t>(done));
        }
        wfnn.SetExploration(true);
        for (const auto& e : RunEpisodes(train_config, batch_seeds, wfnn, &wfnn, batch_ids)) {
          for (const auto& t : e.transitions) {
            if (wfnn.Add(t)) owed += experiment.learner.replay_ratio;
          }
          steps += static_cast<long>(e.transitions.size());
        }
        // The learner service's debt rule, paid now: nothing before min_replay transitions.
        if (static_cast<int>(wfnn.ReplaySize()) >= experiment.learner.min_replay && owed >= 1.0) {
          const int n = static_cast<int>(owed);
          wfnn.TrainSteps(n);
          owed -= n;
          wfnn.Publish();
        }
        const bool at_end = done == experiment.train.episodes;
        if (done % eval_every == 0 || at_end) {
          wfnn.SetExploration(false);
          last = Evaluate(wfnn, eval_config, eval_episodes, eval_seed,
                          at_end && seed == seeds.back() ? trace_csv : "");
          // Pursuing: lag within one period with every episode tracked (as report.json's
          // eval_curve; a camera that hardly moves has a lag estimate of 0).
          if (first_within < 0 && last.Metric("lag_s") <= period &&
              last.summary.success_mean >= 1.0) {
            first_within = steps;
          }
          PrintPoint(steps, last);
        }
      }
      wfnn.SetExploration(false);
      if (!q_check.empty()) {
        std::vector<uint64_t> check_seeds;
        for (int e = 0; e < 12; ++e) check_seeds.push_back(core::EpisodeSeed(eval_seed, e));
        auto reference = MakeBaseline(q_check, eval_config);
        PrintQCheck(q_check.c_str(), *reference, wfnn, config, eval_config, check_seeds);
        PrintQCheck("greedy WFNN", wfnn, wfnn, config, eval_config, check_seeds);
      }
      const auto probe = robots::head::RunHeadProbe(wfnn, "joint-position", swing_config);
      const auto fit = [&](const char* key) {
        return probe.at(key).is_number() ? probe.at(key).get<double>() : std::nan("");
      };
      std::printf("  first lag <= %.3f s after %ld steps; joint-position probe: r_pendulum %.3f, "
                  "rmse_pendulum %.1f, rmse_static %.1f rad/s^2; %.1f s wall\n",
                  period, first_within, fit("r_pendulum"), fit("rmse_pendulum"), fit("rmse_static"),
                  watch.Seconds());
      final_lags.push_back(last.Metric("lag_s"));
      final_rewards.push_back(last.mean_reward);
    }
    std::printf("final lag over %zu seeds: %s s\nfinal reward per step: %s\n", final_lags.size(),
                Stats(final_lags).c_str(), Stats(final_rewards).c_str());
    return 0;
  } catch (const core::UsageError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
