// SPDX-License-Identifier: MIT
// What the two harnesses of tools/bench-original share: a file's text, and the Fetch arm's
// parameters under the names the authors' RobotModel reads (ros/ros.h's parameter map).
#pragma once

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include <ros/ros.h>

namespace bench_original {

inline std::string read_text(const char* tool, const char* path) {
  std::ifstream f(path);
  if (!f) {
    std::fprintf(stderr, "%s: cannot read %s\n", tool, path);
    std::exit(2);
  }
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// The chain torso_lift_link -> tip of the URDF's text under the node's namespace ns (with its
// trailing slash); the upper limits of the notes, the lower ones and the velocity limits as
// each launch file gives them (PrediKCT's gives the lower ones as magnitudes).
inline void set_fetch_parameters(const std::string& ns, const char* tip, const double (&lower)[7],
                                 const double (&velocity)[7], const std::string& urdf_text) {
  const double inf = std::numeric_limits<double>::infinity();
  const double upper[7] = {1.6057, 1.51844, inf, 2.25147, inf, 2.18166, inf};
  ros::param::set(ns + "planning_root_link", std::string("torso_lift_link"));
  ros::param::set(ns + "planning_tip_link", std::string(tip));
  ros::param::set(ns + "number_of_joints", 7);
  for (int i = 0; i < 7; ++i) {
    const std::string j = ns + "joint" + std::to_string(i);
    ros::param::set(j + "_pos_up_limit", upper[i]);
    ros::param::set(j + "_pos_down_limit", lower[i]);
    ros::param::set(j + "_vel_limit", velocity[i]);
  }
  ros::param::set("/planning_robot_urdf", urdf_text);
}

// Stops the tool unless the authors' RobotModel (PrediKCS's or PrediKCT's class) found the
// Fetch arm's 7 joints in the chain set_fetch_parameters named.
template <class RobotModel>
void require_arm(const char* tool, RobotModel& robot) {  // PrediKCT's getter is not const
  if (robot.GetNumberOfJoints() == 7) return;
  std::fprintf(stderr, "%s: the chain has %d joints, not 7\n", tool, robot.GetNumberOfJoints());
  std::exit(1);
}

}  // namespace bench_original
