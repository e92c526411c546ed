// The built-in robots: adding one is one folder under robots/ and one line here.
#include "pursuit/robots/head/head_robot.hpp"
#include "pursuit/robots/mobile/mobile_robot.hpp"
#include "pursuit/robots/registry.hpp"
#include "pursuit/robots/snake/snake_robot.hpp"

namespace pursuit::robots {

RobotRegistry& Robots() {
  static RobotRegistry* registry = [] {
    auto* r = new RobotRegistry();  // never destroyed: services may ask for it while exiting
    r->Add(head::MakeHeadRobot());
    r->Add(snake::MakeSnakeRobot());
    r->Add(mobile::MakeMobileRobot());
    return r;
  }();
  return *registry;
}

}  // namespace pursuit::robots
