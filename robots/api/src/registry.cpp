#include "pursuit/robots/registry.hpp"

#include <algorithm>
#include <stdexcept>

#include "pursuit/core/errors.hpp"

namespace pursuit::robots {

nlohmann::json Robot::RunProbe(learn::Policy& /*policy*/, const std::string& probe,
                               const Scenario& scenario) const {
  throw core::UsageError("robot " + Name() + " has no probe '" + probe + "' (scenario " +
                         scenario.Name() + ")");
}

void RobotRegistry::Add(std::unique_ptr<Robot> robot) {
  if (!robot) throw std::invalid_argument("RobotRegistry::Add: null robot");
  if (Find(robot->Name()) != nullptr) {
    throw std::invalid_argument("robot '" + robot->Name() + "' is registered twice");
  }
  for (const auto& s : robot->Scenarios()) {
    if (const Robot* owner = FindForScenario(s)) {
      throw std::invalid_argument("scenario '" + s + "' of robot " + robot->Name() +
                                  " is already robot " + owner->Name() + "'s");
    }
  }
  robots_.push_back(std::move(robot));
}

const Robot* RobotRegistry::Find(const std::string& robot_name) const {
  for (const auto& r : robots_) {
    if (r->Name() == robot_name) return r.get();
  }
  return nullptr;
}

const Robot* RobotRegistry::FindForScenario(const std::string& scenario) const {
  for (const auto& r : robots_) {
    const auto names = r->Scenarios();
    if (std::find(names.begin(), names.end(), scenario) != names.end()) return r.get();
  }
  return nullptr;
}

const Robot& RobotRegistry::ForScenario(const std::string& scenario) const {
  if (const Robot* r = FindForScenario(scenario)) return *r;
  throw core::UsageError("unknown scenario '" + scenario +
                         "'; known scenarios: " + core::JoinNames(Scenarios()));
}

std::unique_ptr<Scenario> RobotRegistry::Build(const std::string& scenario,
                                               const std::string& overrides_yaml,
                                               const std::string& origin) const {
  return ForScenario(scenario).Build(scenario, overrides_yaml, origin);
}

const Robot* RobotRegistry::FindForProbe(const std::string& probe) const {
  for (const auto& r : robots_) {
    const auto names = r->Probes();
    if (std::find(names.begin(), names.end(), probe) != names.end()) return r.get();
  }
  return nullptr;
}

std::vector<std::string> RobotRegistry::RobotNames() const {
  std::vector<std::string> names;
  for (const auto& r : robots_) names.push_back(r->Name());
  return names;
}

std::vector<std::string> RobotRegistry::Scenarios() const {
  std::vector<std::string> names;
  for (const auto& r : robots_) {
    for (auto& s : r->Scenarios()) names.push_back(std::move(s));
  }
  return names;
}

std::vector<std::string> RobotRegistry::Baselines() const {
  std::vector<std::string> names;
  for (const auto& r : robots_) {
    for (auto& b : r->Baselines()) names.push_back(std::move(b));
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<std::string> RobotRegistry::Probes() const {
  std::vector<std::string> names;
  for (const auto& r : robots_) {
    for (auto& p : r->Probes()) names.push_back(std::move(p));
  }
  return names;
}

}  // namespace pursuit::robots
