#pragma once
// The best of a run's evaluated checkpoints (eval.keep_best): each periodic evaluation offers its
// checkpoint with a score, higher better (the success rate on held-out episodes); the final
// evaluation then runs the best one instead of the last. A tie goes to the later checkpoint,
// which has learned from more experience. A WFNN servo finds servoing and loses it again within
// 20 episodes (docs/results/mobile.md): the last checkpoint is then rarely the best one.

#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace pursuit::coord {

class BestCheckpoint {
 public:
  struct Point {
    std::string path;      // where the checkpoint is kept
    double score = 0.0;
    uint64_t episodes = 0;  // training episodes when it was written
    uint64_t env_steps = 0;
  };

  // Whether a checkpoint of `score` would become the best: at least the best's so far (a
  // non-finite score never does).
  bool WouldTake(double score) const;
  // Whether `point` becomes the best (WouldTake its score).
  bool Offer(const Point& point);
  const std::optional<Point>& Best() const { return best_; }
  // {"path", "score", "episodes", "env_steps"}, or null before any offer was taken.
  nlohmann::json Json() const;

 private:
  std::optional<Point> best_;
};

}  // namespace pursuit::coord
