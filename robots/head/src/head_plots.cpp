#include "head_plots.hpp"

#include <cmath>

#include "pursuit/eval/plot.hpp"

namespace pursuit::robots::head {

namespace {

std::vector<double> Times(size_t n, double dt) {
  std::vector<double> t(n);
  for (size_t i = 0; i < n; ++i) t[i] = static_cast<double>(i) * dt;
  return t;
}

std::vector<double> Degrees(const std::vector<double>& rad) {
  std::vector<double> out(rad.size());
  for (size_t i = 0; i < rad.size(); ++i) out[i] = rad[i] * 180.0 / M_PI;
  return out;
}

}  // namespace

std::vector<std::string> WriteHeadTracePlots(const std::string& prefix, const std::string& title,
                                             const eval::HeadTrace& tr) {
  const auto t = Times(tr.x_px.size(), tr.dt);
  std::vector<std::string> files;
  const std::string error_png = prefix + "error.png";
  eval::WritePlotPng(error_png,
                     {title + ": target error in the image", "time (s)", "px, px/s /10"},
                     {{"position x (px)", t, tr.x_px, {200, 60, 20}},
                      {"velocity dx / 10 (px/s)", t,
                       [&] {
                         std::vector<double> v(tr.dx_pxps);
                         for (auto& x : v) x /= 10.0;
                         return v;
                       }(),
                       {30, 140, 30}}});
  files.push_back(error_png);
  const std::string joint_png = prefix + "joint.png";
  eval::WritePlotPng(joint_png,
                     {title + ": joint velocity", "time (s)", "deg/s"},
                     {{"commanded", t, Degrees(tr.action), {20, 20, 200}},
                      {"joint velocity", t, Degrees(tr.joint_velocity), {160, 100, 20}}});
  files.push_back(joint_png);
  const std::string angles_png = prefix + "angles.png";
  eval::WritePlotPng(angles_png, {title + ": pursuit", "time (s)", "deg"},
                     {{"target bearing", t, Degrees(tr.target_bearing), {20, 20, 200}},
                      {"camera angle", t, Degrees(tr.joint_angle), {200, 60, 20}}});
  files.push_back(angles_png);
  return files;
}

}  // namespace pursuit::robots::head
