// SPDX-License-Identifier: MIT
// pks_ros_arm_sim: a small simulated Fetch arm for the tests and the demo (docs/ros.md).
//
// Integrates the commanded joint velocities (sensor_msgs/JointState `joint_commands`, velocity
// by name) into `joint_states` at a fixed rate: q += qdot dt, a perfect velocity-controlled
// plant, as the robot's drives would be seen at 100 Hz. The message carries extra joints
// (torso_lift_joint, the fingers) and lists the arm joints in reverse order, so that a
// controller must match by name. It also publishes `~tip_twist` (geometry_msgs/TwistStamped):
// J(q) qdot at the state each command acted on, from the library's Jacobian (pks_jacobian, the
// robot model only), so that a test can check that the arm follows the operator's twist.
// `~pause` (std_msgs/Bool) stops publishing joint states (a dead driver; fault injection).
//
// Parameters: ~rate (Hz, 100), ~robot (fetch_gripper), ~initial_positions (7 values, the
// authors' start pose by default), ~command_timeout (s, 0.5: older commands are not applied).
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <geometry_msgs/TwistStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Bool.h>

#include "predikcs.h"

namespace {

struct Sim {
  pks_controller_t* ctl = nullptr;
  pks_robot_info_t info{};
  double q[PKS_MAX_DOF] = {0};
  double qdot[PKS_MAX_DOF] = {0};
  ros::Time cmd_time;
  bool paused = false;
  ros::Publisher tip;
  unsigned long commands = 0;

  void on_command(const sensor_msgs::JointState::ConstPtr& m) {
    if (m->velocity.size() != m->name.size()) return;
    double v[PKS_MAX_DOF] = {0};
    int found = 0;
    for (size_t i = 0; i < m->name.size(); ++i)
      for (int j = 0; j < info.dof; ++j)
        if (m->name[i] == info.joint_name[j]) {
          v[j] = m->velocity[i];
          ++found;
        }
    if (found != info.dof) return;
    for (int j = 0; j < info.dof; ++j)
      if (!std::isfinite(v[j])) return;
    std::memcpy(qdot, v, sizeof v);
    cmd_time = ros::Time::now();
    ++commands;
    double J[6 * PKS_MAX_DOF];
    if (pks_jacobian(ctl, q, J) != PKS_OK) return;
    double t[6] = {0, 0, 0, 0, 0, 0};
    for (int r = 0; r < 6; ++r)
      for (int j = 0; j < info.dof; ++j) t[r] += J[6 * j + r] * qdot[j];
    geometry_msgs::TwistStamped ts;
    ts.header.stamp = m->header.stamp;
    ts.header.frame_id = info.root_link;
    ts.twist.linear.x = t[0];
    ts.twist.linear.y = t[1];
    ts.twist.linear.z = t[2];
    ts.twist.angular.x = t[3];
    ts.twist.angular.y = t[4];
    ts.twist.angular.z = t[5];
    tip.publish(ts);
  }
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "arm_sim");
  ros::NodeHandle nh, pn("~");
  Sim s;
  std::string robot = "fetch_gripper";
  pn.getParam("robot", robot);
  double rate = 100.0, timeout = 0.5;
  pn.getParam("rate", rate);
  pn.getParam("command_timeout", timeout);
  pks_config_t cfg;
  if (pks_config_default(&cfg, PKS_PRESET_MIN_NORM, robot.c_str()) != PKS_OK) {
    ROS_FATAL("arm_sim: unknown robot %s", robot.c_str());
    return 2;
  }
  cfg.profile = PKS_PROFILE_MCU;
  const size_t size = pks_controller_size(PKS_PROFILE_MCU);
  void* mem = std::aligned_alloc(PKS_CONTROLLER_ALIGN, size);
  if (mem == nullptr || pks_init(mem, size, &cfg, &s.ctl) != PKS_OK || pks_get_robot_info(s.ctl, &s.info) != PKS_OK) {
    ROS_FATAL("arm_sim: cannot build the robot model");
    return 2;
  }
  const double start[7] = {0.0, -1.0, 0.0, 0.95, 0.0, 1.06, 0.0};  // the authors' start pose
  std::vector<double> init(start, start + 7);
  pn.getParam("initial_positions", init);
  if (static_cast<int>(init.size()) != s.info.dof) {
    ROS_FATAL("arm_sim: ~initial_positions needs %d values", s.info.dof);
    return 2;
  }
  for (int j = 0; j < s.info.dof; ++j) s.q[j] = init[static_cast<size_t>(j)];

  ros::Publisher js = nh.advertise<sensor_msgs::JointState>("joint_states", 10);
  s.tip = pn.advertise<geometry_msgs::TwistStamped>("tip_twist", 100);
  ros::Subscriber sub = nh.subscribe("joint_commands", 10, &Sim::on_command, &s, ros::TransportHints().tcpNoDelay());
  ros::Subscriber pause = pn.subscribe<std_msgs::Bool>("pause", 10, [&s](const std_msgs::Bool::ConstPtr& b) { s.paused = b->data; });

  while (ros::ok() && ros::Time::now().isZero()) {  // simulated time: wait for /clock
    ros::spinOnce();
    ros::WallDuration(0.001).sleep();
  }
  ros::Rate r(rate);
  ros::Time last = ros::Time::now();
  while (ros::ok()) {
    ros::spinOnce();
    const ros::Time now = ros::Time::now();
    double dt = (now - last).toSec();
    last = now;
    if (dt < 0.0 || dt > 1.0) dt = 0.0;  // the clock jumped
    const bool fresh = !s.cmd_time.isZero() && (now - s.cmd_time).toSec() <= timeout;
    for (int j = 0; j < s.info.dof; ++j) {
      if (!fresh) s.qdot[j] = 0.0;
      s.q[j] += s.qdot[j] * dt;
    }
    if (!s.paused) {
      sensor_msgs::JointState m;
      m.header.stamp = now;
      m.name.push_back("torso_lift_joint");
      m.position.push_back(0.0);
      m.velocity.push_back(0.0);
      for (int j = s.info.dof - 1; j >= 0; --j) {
        m.name.push_back(s.info.joint_name[j]);
        m.position.push_back(s.q[j]);
        m.velocity.push_back(s.qdot[j]);
      }
      m.name.push_back("l_gripper_finger_joint");
      m.position.push_back(0.05);
      m.velocity.push_back(0.0);
      js.publish(m);
    }
    r.sleep();
  }
  std::free(mem);
  return 0;
}
