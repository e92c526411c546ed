#pragma once
// The three plots of a traced head episode: target error in the image, joint velocity, and the
// target's bearing against the camera angle.

#include <string>
#include <vector>

#include "pursuit/robots/head/head_metrics.hpp"

namespace pursuit::robots::head {

// Writes <prefix>error.png, <prefix>joint.png and <prefix>angles.png; returns their paths.
std::vector<std::string> WriteHeadTracePlots(const std::string& prefix, const std::string& title,
                                             const eval::HeadTrace& trace);

}  // namespace pursuit::robots::head
