#include "pursuit/coord/best_checkpoint.hpp"

#include <cmath>

namespace pursuit::coord {

bool BestCheckpoint::WouldTake(double score) const {
  return std::isfinite(score) && (!best_ || score >= best_->score);
}

bool BestCheckpoint::Offer(const Point& point) {
  if (!WouldTake(point.score)) return false;
  best_ = point;
  return true;
}

nlohmann::json BestCheckpoint::Json() const {
  if (!best_) return nullptr;
  return {{"path", best_->path},
          {"score", best_->score},
          {"episodes", best_->episodes},
          {"env_steps", best_->env_steps}};
}

}  // namespace pursuit::coord
