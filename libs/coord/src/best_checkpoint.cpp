#include "pursuit/coord/best_checkpoint.hpp"

#include <cmath>

namespace pursuit::coord {

bool BestCheckpoint::Offer(const Point& point) {
  if (!std::isfinite(point.score)) return false;
  if (best_ && point.score < best_->score) return false;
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
