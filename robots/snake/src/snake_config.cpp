#include <string>
#include <vector>

#include "pursuit/core/errors.hpp"
#include "pursuit/robots/snake/snake_config.hpp"

namespace pursuit::sim {

TrackConfig TrainingTrack() {
  TrackConfig track;
  track.name = "training";
  TrackSegment straight;
  straight.kind = TrackSegment::kStraight;
  straight.length_m = 8.0;
  TrackSegment periods;
  periods.kind = TrackSegment::kRandomPeriods;
  periods.lateral_m_per_step = 0.05;
  periods.period_min_steps = 30;
  periods.period_max_steps = 210;
  track.segments = {straight, periods};
  return track;
}

TrackConfig EvaluationTrack() {
  TrackConfig track;
  track.name = "evaluation";
  TrackSegment straight;
  straight.kind = TrackSegment::kStraight;
  straight.length_m = 8.0;
  TrackSegment turn;
  turn.kind = TrackSegment::kTurn;
  turn.angle_deg = -90.0;
  turn.radius_m = 0.0;
  TrackSegment circle;
  circle.kind = TrackSegment::kCircle;
  circle.radius_m = 40.0;
  circle.clockwise = true;
  circle.angle_deg = 0.0;
  track.segments = {straight, turn, circle};
  track.finish_below_x_m = track.start_x_m - 14.0;
  return track;
}

const std::vector<std::string>& KnownSnakeScenarios() {
  static const std::vector<std::string> kNames{"snake/train", "snake/eval"};
  return kNames;
}

SnakeScenarioConfig DefaultSnakeScenario(const std::string& name, SnakeControlMode mode) {
  SnakeScenarioConfig config;
  config.name = name;
  config.mode = mode;
  if (name == "snake/train") {
    config.track = TrainingTrack();
  } else if (name == "snake/eval") {
    config.track = EvaluationTrack();
  } else {
    throw core::UsageError("unknown snake scenario '" + name +
                           "'; accepted: " + core::JoinNames(KnownSnakeScenarios()));
  }
  return config;
}

int SnakeActionSize(SnakeControlMode mode, const SnakeRobotConfig& robot) {
  switch (mode) {
    case SnakeControlMode::kDirect:
      return robot.links - 1;
    case SnakeControlMode::kIndirect:
      return 1;
    case SnakeControlMode::kIndirectPlus:
      return 3;
  }
  return 0;
}

}  // namespace pursuit::sim
