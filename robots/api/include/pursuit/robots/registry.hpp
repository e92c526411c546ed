#pragma once
// Robots by name and by scenario. A scenario belongs to the robot that lists it ("head/swing" to
// the head); a frame's robot field names its robot. The process-wide registry, Robots(), holds
// the built-in robots (robots/builtin_robots.cpp: one line per robot); tests add their own.

#include <memory>
#include <string>
#include <vector>

#include "pursuit/robots/robot.hpp"

namespace pursuit::robots {

class RobotRegistry {
 public:
  // Throws std::invalid_argument when the robot's name or one of its scenarios is taken.
  void Add(std::unique_ptr<Robot> robot);

  const std::vector<std::unique_ptr<Robot>>& All() const { return robots_; }
  const Robot* Find(const std::string& robot_name) const;  // null when unknown
  const Robot* FindForScenario(const std::string& scenario) const;
  // Throws core::UsageError "unknown scenario 'x'; known scenarios: ..." when none lists it.
  const Robot& ForScenario(const std::string& scenario) const;
  // ForScenario(scenario).Build(...).
  std::unique_ptr<Scenario> Build(const std::string& scenario, const std::string& overrides_yaml,
                                  const std::string& origin) const;
  const Robot* FindForProbe(const std::string& probe) const;

  std::vector<std::string> RobotNames() const;  // registration order
  std::vector<std::string> Scenarios() const;   // every robot's, registration order
  std::vector<std::string> Baselines() const;   // every robot's, sorted
  std::vector<std::string> Probes() const;

 private:
  std::vector<std::unique_ptr<Robot>> robots_;
};

// The registry with the built-in robots registered (on first use).
RobotRegistry& Robots();

}  // namespace pursuit::robots
