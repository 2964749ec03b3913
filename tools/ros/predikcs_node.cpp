// SPDX-License-Identifier: MIT
// predikcs_node: a ROS 1 node around the C ABI (capi/include/predikcs.h), docs/ros.md.
//
// It runs in place of the authors' PrediKCS/PrediKCT controller nodes (their topic and parameter
// names) and of MoveIt Servo's twist interface (~delta_twist_cmds, ~status, Servo's parameter
// names where they mean the same). The node is a shell: it turns messages into pks_input_t,
// calls pks_step / pks_search at a fixed rate and publishes pks_output_t. Every decision about
// motion (the law, the guards, the stale ramp, the refusal of bad input) is the library's; the
// node hands even a malformed joint state to pks_step (as a wrong dof or a NaN), so that the
// library refuses it, commands zero and counts it. The only velocities the node writes itself
// are zeros: before the first joint state and the last command at shutdown.
//
// Threads: one. Callbacks run from ros::spinOnce() in the loop, between library calls, so the
// controller is never entered concurrently.
#include <dirent.h>
#include <sched.h>
#include <signal.h>
#include <sys/mman.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/Twist.h>
#include <geometry_msgs/TwistStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>
#include <std_msgs/Int8.h>
#include <std_msgs/String.h>
#include <ros/message_traits.h>
#include <ros/serialization.h>

#include "predikcs.h"

namespace pks_ros {
// A message of any type whose content is not read: the gripper goal only counts. This is what
// topic_tools::ShapeShifter does for a subscriber (md5sum and type "*"), without its copy of the
// bytes: Debian's ShapeShifter::read passes NULL to memcpy for an empty message (UBSan, at
// topic_tools/shape_shifter.h:230), which a std_msgs/Empty gripper goal triggers.
struct AnyMessage {
  using ConstPtr = boost::shared_ptr<const AnyMessage>;
};
}  // namespace pks_ros

namespace ros {
namespace message_traits {
template <>
struct MD5Sum<pks_ros::AnyMessage> {
  static const char* value() { return "*"; }
  static const char* value(const pks_ros::AnyMessage&) { return "*"; }
};
template <>
struct DataType<pks_ros::AnyMessage> {
  static const char* value() { return "*"; }
  static const char* value(const pks_ros::AnyMessage&) { return "*"; }
};
template <>
struct Definition<pks_ros::AnyMessage> {
  static const char* value() { return ""; }
  static const char* value(const pks_ros::AnyMessage&) { return ""; }
};
}  // namespace message_traits
namespace serialization {
template <>
struct Serializer<pks_ros::AnyMessage> {
  template <typename Stream>
  inline static void read(Stream&, pks_ros::AnyMessage&) {}
  template <typename Stream>
  inline static void write(Stream&, const pks_ros::AnyMessage&) {}
  inline static uint32_t serializedLength(const pks_ros::AnyMessage&) { return 0; }
};
}  // namespace serialization
}  // namespace ros

namespace {

volatile sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

int64_t monotonic_ns(void*) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

// A start-up error: names the parameter, and the node exits with status 2.
struct ParamError {
  std::string param, what;
};

[[noreturn]] void param_fail(const std::string& param, const std::string& what) {
  throw ParamError{param, what};
}

// Exact (17 digits: the JSON of the cycle log round-trips) and short (messages).
std::string num(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}
std::string shortnum(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.10g", x);
  return b;
}

// Servo's status codes (moveit_servo/status_codes.h) where they mean the same.
enum ServoStatus : int8_t {
  kServoInvalid = -1,
  kServoNoWarning = 0,
  kServoDecelerateForSingularity = 1,
  kServoJointBound = 5
};

struct Presets {
  const char* name;
  pks_preset_t preset;
};
const Presets kPresets[] = {{"min_norm", PKS_PRESET_MIN_NORM},
                            {"damped", PKS_PRESET_DAMPED},
                            {"gradient_projection", PKS_PRESET_GRADIENT_PROJECTION},
                            {"predikct", PKS_PRESET_PREDIKCT},
                            {"predikcs_short", PKS_PRESET_PREDIKCS_SHORT},
                            {"predikcs_long", PKS_PRESET_PREDIKCS_LONG},
                            {"predikcs_on_robot", PKS_PRESET_PREDIKCS_ON_ROBOT}};
struct Algorithms {
  const char* name;
  pks_algorithm_t algorithm;
};
const Algorithms kAlgorithms[] = {{"min_norm", PKS_ALGORITHM_MIN_NORM},
                                  {"damped", PKS_ALGORITHM_DAMPED},
                                  {"gradient_projection", PKS_ALGORITHM_GRADIENT_PROJECTION},
                                  {"predikct", PKS_ALGORITHM_PREDIKCT},
                                  {"predikcs", PKS_ALGORITHM_PREDIKCS}};

class Node {
 public:
  explicit Node(ros::NodeHandle& nh, ros::NodeHandle& pn) : nh_(nh), pn_(pn) {}
  ~Node() { std::free(mem_); }
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  void configure();  // throws ParamError
  void run();

 private:
  // --- parameters ------------------------------------------------------------------------
  bool has(const std::string& k) const { return pn_.hasParam(k); }
  double get_double(const std::string& k, double def, double lo, double hi) const {
    if (!has(k)) return def;
    double v = 0.0;
    int iv = 0;
    if (!pn_.getParam(k, v)) {
      if (!pn_.getParam(k, iv)) param_fail(k, "is not a number");
      v = iv;
    }
    if (!(v >= lo && v <= hi)) param_fail(k, shortnum(v) + " is outside [" + shortnum(lo) + ", " + shortnum(hi) + "]");
    return v;
  }
  int get_int(const std::string& k, int def, int lo, int hi) const {
    if (!has(k)) return def;
    int v = 0;
    double dv = 0.0;
    if (!pn_.getParam(k, v)) {
      if (!pn_.getParam(k, dv) || dv != std::floor(dv) || !(dv >= -1e9 && dv <= 1e9))
        param_fail(k, "is not an integer");
      v = static_cast<int>(dv);
    }
    if (v < lo || v > hi) param_fail(k, std::to_string(v) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
  }
  bool get_bool(const std::string& k, bool def) const {
    if (!has(k)) return def;
    bool v = false;
    if (!pn_.getParam(k, v)) param_fail(k, "is not a boolean");
    return v;
  }
  std::string get_string(const std::string& k, const std::string& def) const {
    if (!has(k)) return def;
    std::string v;
    if (!pn_.getParam(k, v)) param_fail(k, "is not a string");
    return v;
  }
  std::vector<double> get_vector(const std::string& k) const {
    std::vector<double> v;
    XmlRpc::XmlRpcValue x;
    if (!pn_.getParam(k, x) || x.getType() != XmlRpc::XmlRpcValue::TypeArray)
      param_fail(k, "is not a list of numbers");
    for (int i = 0; i < x.size(); ++i) {
      if (x[i].getType() == XmlRpc::XmlRpcValue::TypeDouble) v.push_back(static_cast<double>(x[i]));
      else if (x[i].getType() == XmlRpc::XmlRpcValue::TypeInt) v.push_back(static_cast<int>(x[i]));
      else param_fail(k, "is not a list of numbers");
      if (!std::isfinite(v.back())) param_fail(k, "holds a value that is not finite");
    }
    return v;
  }

  // --- callbacks ---------------------------------------------------------------------------
  void on_joint_state(const sensor_msgs::JointState::ConstPtr& m);
  void on_twist(const geometry_msgs::Twist::ConstPtr& m);
  void on_twist_stamped(const geometry_msgs::TwistStamped::ConstPtr& m);
  void on_gripper(const pks_ros::AnyMessage::ConstPtr&) { ++gripper_events_; ++gripper_total_; }

  // --- the loop ----------------------------------------------------------------------------
  void cycle(const ros::Time& now);
  void publish_command(const ros::Time& now, const double* qdot);
  void publish_diagnostics(const ros::Time& now, uint32_t flags, pks_status_t st);
  void write_timing() const;
  double rel(const ros::Time& t) const { return (t - t0_).toSec(); }

  ros::NodeHandle& nh_;
  ros::NodeHandle& pn_;
  ros::Subscriber sub_js_, sub_twist_, sub_servo_, sub_gripper_;
  ros::Publisher pub_cmd_, pub_array_, pub_status_, pub_diag_, pub_rec_, pub_cycle_;

  pks_config_t cfg_{};
  void* mem_ = nullptr;
  pks_controller_t* ctl_ = nullptr;
  pks_robot_info_t info_{};
  int dof_ = 0;
  // msg_index_[j]: position of robot joint j in the user's joint order (joint{i}_name).
  std::vector<std::string> user_names_;
  std::vector<int> user_of_robot_;

  double period_s_ = 0.01;
  double joint_state_timeout_s_ = 0.25;  // measured velocities only from a state this fresh
  pks_budget_t step_budget_{0, 0};
  bool idle_search_ = true;
  int64_t idle_margin_ns_ = 1000000;
  bool publish_array_ = false, publish_recording_ = false, publish_cycle_ = false;
  std::vector<std::string> frames_;  // accepted TwistStamped frame ids ("" always)
  std::string timing_file_;
  int sched_priority_ = 0;  // > 0: SCHED_FIFO at this priority, memory locked (needs the right)

  // Latest inputs. The joint state is kept as the library will see it (dof as found).
  bool have_js_ = false;
  int js_dof_ = 0;
  bool js_has_qdot_ = false;
  double js_q_[PKS_MAX_DOF] = {0};
  double js_qdot_[PKS_MAX_DOF] = {0};
  ros::Time js_time_;
  bool have_twist_ = false;
  double twist_[6] = {0, 0, 0, 0, 0, 0};
  ros::Time twist_time_;
  bool twist_zero_stamp_ = false;  // Servo: a zero stamp is stale
  uint32_t gripper_events_ = 0;

  // Node counters (the library counts its own, pks_diagnostics_t).
  uint64_t cycles_ = 0, js_refused_ = 0, twist_refused_ = 0, frame_refused_ = 0, missed_ticks_ = 0,
           no_state_cycles_ = 0, gripper_total_ = 0, overrun_cycles_ = 0;
  std::string last_refusal_;
  ros::Time t0_, last_diag_;
  bool started_ = false;

  struct Timing {
    int64_t start_ns, step_ns, idle_ns, step_units, idle_units;
    uint32_t flags;
    int32_t status;
  };
  std::vector<Timing> timing_;
};

void Node::configure() {
  // Robot: ours by name, or the authors' planning_root_link / planning_tip_link.
  std::string robot = get_string("robot", "");
  const std::string root = get_string("planning_root_link", "");
  const std::string tip = get_string("planning_tip_link", "");
  if (robot.empty() && (!root.empty() || !tip.empty())) {
    for (int32_t i = 0; i < pks_robot_count() && robot.empty(); ++i) {
      pks_config_t c;
      if (pks_config_default(&c, PKS_PRESET_MIN_NORM, pks_robot_name(i)) != PKS_OK) continue;
      c.profile = PKS_PROFILE_MCU;
      std::vector<unsigned char> m(pks_controller_size(PKS_PROFILE_MCU) + PKS_CONTROLLER_ALIGN);
      void* p = m.data() + (PKS_CONTROLLER_ALIGN - reinterpret_cast<uintptr_t>(m.data()) % PKS_CONTROLLER_ALIGN) % PKS_CONTROLLER_ALIGN;
      pks_controller_t* tmp = nullptr;
      pks_robot_info_t ri;
      if (pks_init(p, pks_controller_size(PKS_PROFILE_MCU), &c, &tmp) != PKS_OK ||
          pks_get_robot_info(tmp, &ri) != PKS_OK)
        continue;
      if ((root.empty() || root == ri.root_link) && (tip.empty() || tip == ri.tip_link)) robot = ri.name;
    }
    if (robot.empty())
      param_fail(tip.empty() ? "planning_root_link" : "planning_tip_link",
                 "no compiled-in robot has root '" + root + "' and tip '" + tip + "'");
  }
  if (robot.empty()) robot = "fetch_gripper";

  // Preset, then the algorithm (a preset's parameters may be kept with another algorithm).
  const std::string preset = get_string("preset", "predikcs_on_robot");
  const Presets* pr = nullptr;
  for (const Presets& p : kPresets)
    if (preset == p.name) pr = &p;
  if (pr == nullptr) param_fail("preset", "unknown preset '" + preset + "'");
  if (pks_config_default(&cfg_, pr->preset, robot.c_str()) != PKS_OK)
    param_fail("robot", "no compiled-in robot is called '" + robot + "'");
  if (has("algorithm")) {
    const std::string a = get_string("algorithm", "");
    const Algorithms* al = nullptr;
    for (const Algorithms& x : kAlgorithms)
      if (a == x.name) al = &x;
    if (al == nullptr) param_fail("algorithm", "unknown algorithm '" + a + "'");
    cfg_.algorithm = al->algorithm;
  }
  const std::string profile = get_string("profile", "desktop");
  if (profile == "desktop") cfg_.profile = PKS_PROFILE_DESKTOP;
  else if (profile == "mcu") cfg_.profile = PKS_PROFILE_MCU;
  else param_fail("profile", "unknown profile '" + profile + "' (desktop, mcu)");

  // Loop and guards (Servo's names where they exist).
  period_s_ = get_double("publish_period", 0.01, 1e-3, 1.0);
  cfg_.period_s = period_s_;
  cfg_.stale_timeout_s = get_double("incoming_command_timeout", cfg_.stale_timeout_s, 1e-3, 3600.0);
  joint_state_timeout_s_ = get_double("joint_state_timeout", cfg_.stale_timeout_s, 1e-3, 3600.0);
  cfg_.seed = static_cast<uint64_t>(get_int("seed", 1, 0, 2147483647));
  cfg_.accel_limit_rad_s2 = get_double("accel_limit", cfg_.accel_limit_rad_s2, 1e-3, 1e4);
  cfg_.limit_output_accel = get_bool("limit_output_accel", cfg_.limit_output_accel != 0) ? 1 : 0;
  cfg_.q_margin_rad = get_double("q_margin", cfg_.q_margin_rad, 1e-6, 10.0);
  const double joint_margin = get_double("joint_limit_margin", 0.0, 0.0, 1.0);

  // Search budget: ns of the node's monotonic clock (the port) and/or units.
  const double budget_frac = get_double("search_budget_fraction", 0.3, 0.0, 0.9);
  const int64_t budget_ns = static_cast<int64_t>(get_double("search_budget_ns", budget_frac * period_s_ * 1e9, 0.0, 1e10));
  const int64_t budget_units = static_cast<int64_t>(get_double("search_budget_units", PKS_MAX_BUDGET_UNITS, 0.0, PKS_MAX_BUDGET_UNITS));
  step_budget_.max_units = budget_units;
  step_budget_.budget_ns = budget_ns;
  idle_search_ = get_bool("idle_search", true);
  idle_margin_ns_ = static_cast<int64_t>(get_double("idle_margin_ns", 1e6, 0.0, 1e9));
  if (budget_ns > 0 || idle_search_) {
    cfg_.port.now_ns = monotonic_ns;
    cfg_.port.ctx = nullptr;
  }

  // Operator model: ours (op_model) or the authors' user_model.
  const std::string um = get_string("user_model", get_string("op_model", ""));
  if (!um.empty()) {
    if (um == "goal") cfg_.op.model = PKS_OP_MODEL_GOAL;
    else if (um == "line") cfg_.op.model = PKS_OP_MODEL_LINE;
    else if (um == "gamepad") cfg_.op.model = PKS_OP_MODEL_GAMEPAD;
    else param_fail(has("user_model") ? "user_model" : "op_model", "unknown operator model '" + um + "' (goal, line, gamepad)");
  }

  // The authors' voo_spec and reward_params (PrediKCS). Their tau counts decisions of their
  // 10 Hz loop (tau 30 = 3 s); rollout_steps is h in steps of delta_t.
  pks_predikcs_config_t& ks = cfg_.predikcs;
  ks.voo_uniform_prob = get_double("voo_spec/uniform_sample_prob", ks.voo_uniform_prob, 0.0, 1.0);
  const double decision_s = get_double("voo_spec/tau_cycle_s", 0.1, 1e-3, 10.0);
  if (has("voo_spec/tau")) ks.window_s = get_int("voo_spec/tau", 0, 0, 100000) * decision_s;
  ks.rollouts_per_arm = get_int("voo_spec/sample_rollouts", ks.rollouts_per_arm, 1, 1000);
  ks.dt_s = get_double("voo_spec/delta_t", ks.dt_s, 1e-3, 100.0);
  if (has("voo_spec/rollout_steps")) ks.horizon_s = get_int("voo_spec/rollout_steps", 0, 0, 100000) * ks.dt_s;
  ks.gamma = get_double("voo_spec/temporal_discount", ks.gamma, 0.0, 1.0);
  pks_reward_t& rw = cfg_.algorithm == PKS_ALGORITHM_PREDIKCT ? cfg_.predikct.reward : ks.reward;
  rw.distance = get_double("reward_params/distance", rw.distance, -1e6, 1e6);
  rw.manipulability = get_double("reward_params/manipulability", rw.manipulability, -1e6, 1e6);
  rw.joint_limit = get_double("reward_params/limits", rw.joint_limit, -1e6, 1e6);
  if (cfg_.algorithm == PKS_ALGORITHM_PREDIKCT)
    rw.acceleration = get_double("reward_params/jerk", rw.acceleration, -1e6, 1e6);
  ks.alpha = get_double("nullspace_gain", ks.alpha, 0.0, 100.0);

  // The robot as compiled, for names and limits (a throw-away mcu controller).
  {
    pks_config_t c = cfg_;
    c.profile = PKS_PROFILE_MCU;
    c.algorithm = PKS_ALGORITHM_MIN_NORM;
    c.port.now_ns = nullptr;
    std::vector<unsigned char> m(pks_controller_size(PKS_PROFILE_MCU) + PKS_CONTROLLER_ALIGN);
    void* p = m.data() + (PKS_CONTROLLER_ALIGN - reinterpret_cast<uintptr_t>(m.data()) % PKS_CONTROLLER_ALIGN) % PKS_CONTROLLER_ALIGN;
    pks_controller_t* tmp = nullptr;
    const pks_status_t st = pks_init(p, pks_controller_size(PKS_PROFILE_MCU), &c, &tmp);
    if (st != PKS_OK) param_fail("publish_period", std::string("refused by pks_init: ") + pks_status_str(st));
    pks_get_robot_info(tmp, &info_);
  }
  dof_ = info_.dof;

  // Joint names and limits, in the user's order (the authors' joint{i}_*, i from 0).
  const int n = get_int("number_of_joints", dof_, 0, 1000);
  if (n != dof_) param_fail("number_of_joints", std::to_string(n) + ", but robot " + robot + " has " + std::to_string(dof_) + " joints");
  user_names_.assign(static_cast<size_t>(dof_), "");
  user_of_robot_.assign(static_cast<size_t>(dof_), -1);
  for (int i = 0; i < dof_; ++i) {
    const std::string k = "joint" + std::to_string(i) + "_name";
    const std::string name = get_string(k, info_.joint_name[i]);
    int j = -1;
    for (int r = 0; r < dof_; ++r)
      if (name == info_.joint_name[r]) j = r;
    if (j < 0) param_fail(k, "'" + name + "' is not a joint of robot " + robot);
    if (user_of_robot_[static_cast<size_t>(j)] >= 0) param_fail(k, "'" + name + "' is named twice");
    user_of_robot_[static_cast<size_t>(j)] = i;
    user_names_[static_cast<size_t>(i)] = name;
    pks_joint_limits_t& L = cfg_.limits[j];
    const pks_joint_limits_t& U = info_.urdf_limits[j];
    const bool bounded = std::isfinite(U.lower);
    if (bounded) {
      L.lower = std::min(U.lower + joint_margin, 0.5 * (U.lower + U.upper));
      L.upper = std::max(U.upper - joint_margin, 0.5 * (U.lower + U.upper));
    }
    const std::string up = "joint" + std::to_string(i) + "_pos_up_limit";
    const std::string down = "joint" + std::to_string(i) + "_pos_down_limit";
    const std::string vel = "joint" + std::to_string(i) + "_vel_limit";
    if (bounded) {
      // The authors' limits differ from the URDF's by rounding (shoulder_lift 1.51844 against
      // 1.518): up to kLimitSlack wider is taken as the URDF's, with a warning; more is refused.
      const double kLimitSlack = 1e-3;
      const double u = get_double(up, U.upper, U.lower, U.upper + kLimitSlack);
      const double d = get_double(down, U.lower, U.lower - kLimitSlack, U.upper);
      if (u > U.upper || d < U.lower)
        ROS_WARN("predikcs_node: %s [%g, %g] is wider than the URDF's [%g, %g] by rounding: the URDF's is used",
                 name.c_str(), d, u, U.lower, U.upper);
      L.upper = std::min(L.upper, u);
      L.lower = std::max(L.lower, d);
      if (!(L.lower <= L.upper)) param_fail(down, "above " + up);
    } else if (has(up) || has(down)) {
      // The authors write a large number for a continuous joint; accept only "no limit".
      const double u = get_double(up, 1e300, -1e308, 1e308), d = get_double(down, -1e300, -1e308, 1e308);
      if (u < 1e3 || d > -1e3) param_fail(has(up) ? up : down, "joint '" + name + "' is continuous: it has no position limit");
    }
    L.velocity_max = get_double(vel, U.velocity_max, 1e-6, U.velocity_max);
  }

  // The controller, in memory the node owns (aligned, once: nothing allocates in the loop).
  const size_t size = pks_controller_size(cfg_.profile);
  mem_ = std::aligned_alloc(PKS_CONTROLLER_ALIGN, (size + PKS_CONTROLLER_ALIGN - 1) / PKS_CONTROLLER_ALIGN * PKS_CONTROLLER_ALIGN);
  if (mem_ == nullptr) param_fail("profile", "out of memory");
  const pks_status_t st = pks_init(mem_, size, &cfg_, &ctl_);
  if (st != PKS_OK) param_fail("(configuration)", std::string("refused by pks_init: ") + pks_status_str(st));

  // Goals: the authors' joint vectors (user joint order), through the library's FK.
  const int ng = get_int("num_goals", 0, 0, 1000);
  pks_profile_info_t pi;
  pks_profile_info(cfg_.profile, &pi);
  if (ng > pi.max_goals) param_fail("num_goals", std::to_string(ng) + " is above the profile's " + std::to_string(pi.max_goals) + " goals");
  std::vector<pks_pose_t> goals(static_cast<size_t>(ng));
  for (int g = 0; g < ng; ++g) {
    const std::string k = "goal_" + std::to_string(g + 1);
    if (!has(k)) param_fail(k, "missing (num_goals is " + std::to_string(ng) + ")");
    const std::vector<double> v = get_vector(k);
    if (static_cast<int>(v.size()) != dof_) param_fail(k, "has " + std::to_string(v.size()) + " values, not " + std::to_string(dof_));
    double q[PKS_MAX_DOF];
    for (int j = 0; j < dof_; ++j) q[j] = v[static_cast<size_t>(user_of_robot_[static_cast<size_t>(j)])];
    const pks_status_t s = pks_fk(ctl_, q, &goals[static_cast<size_t>(g)], nullptr);
    if (s != PKS_OK) param_fail(k, std::string("refused by pks_fk: ") + pks_status_str(s));
  }
  if (ng > 0) {
    const pks_status_t s = pks_set_goals(ctl_, goals.data(), ng);
    if (s != PKS_OK) param_fail("goal_1", std::string("refused by pks_set_goals: ") + pks_status_str(s));
  }

  frames_.push_back("");
  frames_.push_back(info_.root_link);
  const std::string pf = get_string("planning_frame", "");
  if (!pf.empty()) frames_.push_back(pf);
  publish_array_ = get_bool("publish_float64_multi_array", false);
  publish_recording_ = get_bool("publish_recording", false);
  publish_cycle_ = get_bool("publish_cycle_log", false);
  timing_file_ = get_string("timing_file", "");
  sched_priority_ = get_int("sched_fifo_priority", 0, 0, 99);
  if (!timing_file_.empty()) timing_.reserve(static_cast<size_t>(3600.0 / period_s_));

  // Topics: the authors' (relative, so their launch files' remaps apply), Servo's (private).
  const std::string cmd_topic = get_string("command_out_topic", "joint_commands");
  pub_cmd_ = nh_.advertise<sensor_msgs::JointState>(cmd_topic, 10);
  if (publish_array_)
    pub_array_ = nh_.advertise<std_msgs::Float64MultiArray>(get_string("float64_multi_array_topic", "joint_group_velocity_controller/command"), 10);
  pub_status_ = pn_.advertise<std_msgs::Int8>("status", 10);
  pub_diag_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  if (publish_recording_) pub_rec_ = nh_.advertise<std_msgs::String>("predikct", 100);
  if (publish_cycle_) pub_cycle_ = pn_.advertise<std_msgs::String>("cycle", 1000);
  ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  sub_js_ = nh_.subscribe("joint_states", 10, &Node::on_joint_state, this, hints);
  sub_twist_ = nh_.subscribe("teleop_commands", 10, &Node::on_twist, this, hints);
  sub_servo_ = pn_.subscribe("delta_twist_cmds", 10, &Node::on_twist_stamped, this, hints);
  sub_gripper_ = nh_.subscribe(get_string("gripper_goal_topic", "/gripper_controller/gripper_action/goal"), 10, &Node::on_gripper, this);

  ROS_INFO("predikcs_node %s: robot %s (%s -> %s), preset %s, algorithm %d, profile %s, %.0f Hz, "
           "budget %lld ns / %lld units, idle search %s, %d goals",
           pks_version_string(), robot.c_str(), info_.root_link, info_.tip_link, preset.c_str(),
           static_cast<int>(cfg_.algorithm), profile.c_str(), 1.0 / period_s_,
           static_cast<long long>(budget_ns), static_cast<long long>(budget_units),
           idle_search_ ? "on" : "off", ng);
}

void Node::on_joint_state(const sensor_msgs::JointState::ConstPtr& m) {
  // The library decides what is acceptable: a missing joint or a position array shorter than the
  // names gives a dof below the robot's (PKS_ERR_SIZE), a duplicated name one above it, a NaN
  // stays a NaN (PKS_ERR_NOT_FINITE). Other joints are ignored.
  int found = 0;
  bool qdot_ok = !m->velocity.empty() && m->velocity.size() == m->name.size();
  double q[PKS_MAX_DOF] = {0}, v[PKS_MAX_DOF] = {0};
  for (size_t i = 0; i < m->name.size(); ++i) {
    for (int j = 0; j < dof_; ++j) {
      if (m->name[i] != info_.joint_name[j]) continue;
      ++found;
      if (i < m->position.size()) q[j] = m->position[i];
      else found = -1000;  // fewer positions than names
      if (qdot_ok) v[j] = m->velocity[i];
    }
  }
  js_dof_ = found < 0 ? 0 : found;
  const bool ok = js_dof_ == dof_ && m->position.size() == m->name.size();
  if (!ok) {
    if (js_dof_ == dof_) js_dof_ = 0;  // wrong array sizes with every name present: still refused
    ++js_refused_;
    last_refusal_ = "joint_states: " + std::to_string(m->name.size()) + " names, " +
                    std::to_string(m->position.size()) + " positions, " + std::to_string(found) +
                    " arm joints";
  }
  std::memcpy(js_q_, q, sizeof q);
  std::memcpy(js_qdot_, v, sizeof v);
  js_has_qdot_ = qdot_ok;
  js_time_ = m->header.stamp.isZero() ? ros::Time::now() : m->header.stamp;
  have_js_ = true;
}

void Node::on_twist(const geometry_msgs::Twist::ConstPtr& m) {
  twist_[0] = m->linear.x;
  twist_[1] = m->linear.y;
  twist_[2] = m->linear.z;
  twist_[3] = m->angular.x;
  twist_[4] = m->angular.y;
  twist_[5] = m->angular.z;
  twist_time_ = ros::Time::now();  // geometry_msgs/Twist has no stamp: its arrival
  twist_zero_stamp_ = false;
  have_twist_ = true;
}

void Node::on_twist_stamped(const geometry_msgs::TwistStamped::ConstPtr& m) {
  if (std::find(frames_.begin(), frames_.end(), m->header.frame_id) == frames_.end()) {
    // No tf here: a twist in another frame cannot be used. Refused as a NaN twist, so that the
    // library commands zero and counts it.
    ++frame_refused_;
    last_refusal_ = "delta_twist_cmds: frame '" + m->header.frame_id + "' is not " + info_.root_link;
    for (double& x : twist_) x = NAN;
  } else {
    twist_[0] = m->twist.linear.x;
    twist_[1] = m->twist.linear.y;
    twist_[2] = m->twist.linear.z;
    twist_[3] = m->twist.angular.x;
    twist_[4] = m->twist.angular.y;
    twist_[5] = m->twist.angular.z;
  }
  twist_zero_stamp_ = m->header.stamp.isZero();
  twist_time_ = twist_zero_stamp_ ? ros::Time::now() : m->header.stamp;
  have_twist_ = true;
}

void Node::publish_command(const ros::Time& now, const double* qdot) {
  sensor_msgs::JointState c;
  c.header.stamp = now;
  c.name = user_names_;
  c.velocity.assign(static_cast<size_t>(dof_), 0.0);
  for (int j = 0; j < dof_; ++j) c.velocity[static_cast<size_t>(user_of_robot_[static_cast<size_t>(j)])] = qdot[j];
  pub_cmd_.publish(c);
  if (publish_array_) {
    std_msgs::Float64MultiArray a;
    a.data = c.velocity;
    pub_array_.publish(a);
  }
}

void Node::cycle(const ros::Time& now) {
  const int64_t start_ns = monotonic_ns(nullptr);
  ++cycles_;
  if (!have_js_) {
    // No state yet: nothing to control; command rest.
    ++no_state_cycles_;
    const double zero[PKS_MAX_DOF] = {0};
    publish_command(now, zero);
    std_msgs::Int8 s;
    s.data = kServoInvalid;
    pub_status_.publish(s);
    return;
  }
  pks_input_t in;
  std::memset(&in, 0, sizeof in);
  in.dof = js_dof_;
  in.now_s = rel(now);
  for (int j = 0; j < PKS_MAX_DOF; ++j) in.q_rad[j] = js_q_[j];
  // Measured velocities only from a fresh state; a stale one lets the library take its own last
  // output as the arm's velocity.
  const double js_age = (now - js_time_).toSec();
  in.has_qdot = js_has_qdot_ && js_age <= joint_state_timeout_s_ ? 1 : 0;
  if (in.has_qdot)
    for (int j = 0; j < PKS_MAX_DOF; ++j) in.qdot_rad_s[j] = js_qdot_[j];
  if (have_twist_) {
    for (int i = 0; i < 3; ++i) {
      in.twist_lin_m_s[i] = twist_[i];
      in.twist_ang_rad_s[i] = twist_[3 + i];
    }
    in.twist_time_s = rel(twist_time_);
    // Servo counts a zero stamp as stale: the command is given to the library as issued two
    // timeouts ago, and the library's stale ramp takes over.
    if (twist_zero_stamp_) in.twist_time_s = in.now_s - 2.0 * cfg_.stale_timeout_s;
  } else {
    in.twist_time_s = in.now_s;  // no command yet: a zero twist
  }
  // A command is only as fresh as the state it acts on: when joint states stop, the command
  // goes stale with them and the library ramps the arm to rest.
  in.twist_time_s = std::min(in.twist_time_s, rel(js_time_));
  // A stamp slightly ahead of the node's clock (another host's clock) is not from the future.
  if (in.twist_time_s > in.now_s && in.twist_time_s - in.now_s < 0.05) in.twist_time_s = in.now_s;
  in.gripper_events = gripper_events_;
  gripper_events_ = 0;

  pks_output_t out;
  pks_status_t st = pks_step(ctl_, &in, &step_budget_, &out);
  if (st == PKS_ERR_TIME_BACKWARDS) {
    // The clock restarted (simulated time, a bag played again): start the controller's time
    // over, keeping configuration and goals; this cycle still commands the refused zero.
    pks_reset(ctl_);
    ROS_WARN("predikcs_node: time went backwards; controller reset");
  }
  if (st == PKS_ERR_NOT_FINITE || st == PKS_ERR_SIZE || st == PKS_ERR_OUT_OF_RANGE ||
      st == PKS_ERR_JOINT_OUT_OF_RANGE || st == PKS_ERR_TWIST_FROM_FUTURE) {
    ROS_WARN_THROTTLE(1.0, "predikcs_node: input refused: %s%s%s", pks_status_str(st),
                      last_refusal_.empty() ? "" : "; last refusal: ", last_refusal_.c_str());
  }
  const int64_t step_end_ns = monotonic_ns(nullptr);
  publish_command(now, out.qdot_rad_s);
  if (out.flags & PKS_FLAG_DEADLINE_OVERRUN) ++overrun_cycles_;

  std_msgs::Int8 s;
  if (st != PKS_OK) s.data = kServoInvalid;
  else if (out.flags & PKS_FLAG_OUTSIDE_LIMITS) s.data = kServoJointBound;
  else if (out.flags & PKS_FLAG_NEAR_SINGULAR) s.data = kServoDecelerateForSingularity;
  else s.data = kServoNoWarning;
  pub_status_.publish(s);

  if (publish_recording_) {
    // The authors' recording (std_msgs/String JSON), user joint order. The C ABI gives the
    // nullspace target q*, not the nullspace velocity term: null_vector is q* - q for PrediKCS
    // (the direction the nullspace term pulls along), 0 otherwise (docs/ros.md).
    std::string j = "{\"joint_state\": [";
    for (int i = 0; i < dof_; ++i) {
      const int r = static_cast<int>(std::find(user_of_robot_.begin(), user_of_robot_.end(), i) - user_of_robot_.begin());
      j += (i ? "," : "") + num(in.q_rad[r]);
    }
    j += "], \"teleop_command\": [";
    for (int i = 0; i < 6; ++i) j += (i ? "," : "") + num(i < 3 ? in.twist_lin_m_s[i] : in.twist_ang_rad_s[i - 3]);
    j += "], \"joint_velocity_command\": [";
    for (int i = 0; i < dof_; ++i) {
      const int r = static_cast<int>(std::find(user_of_robot_.begin(), user_of_robot_.end(), i) - user_of_robot_.begin());
      j += (i ? "," : "") + num(out.qdot_rad_s[r]);
    }
    j += "], \"null_vector\": [";
    const bool ks = cfg_.algorithm == PKS_ALGORITHM_PREDIKCS && st == PKS_OK;
    for (int i = 0; i < dof_; ++i) {
      const int r = static_cast<int>(std::find(user_of_robot_.begin(), user_of_robot_.end(), i) - user_of_robot_.begin());
      j += (i ? "," : "") + num(ks ? out.q_target_rad[r] - in.q_rad[r] : 0.0);
    }
    j += "]}";
    std_msgs::String m;
    m.data = j;
    pub_rec_.publish(m);
  }
  if (publish_cycle_) {
    // Everything pks_step saw and returned, exactly (17 digits), robot joint order; a value that
    // JSON cannot hold (NaN, infinity) is written as 0 and marked in "nonfinite".
    bool nonfinite = false;
    auto arr = [&](const char* key, const double* x, int n) {
      std::string a = std::string("\"") + key + "\":[";
      for (int i = 0; i < n; ++i) {
        nonfinite = nonfinite || !std::isfinite(x[i]);
        a += (i ? "," : "") + num(std::isfinite(x[i]) ? x[i] : 0.0);
      }
      return a + "]";
    };
    const double tw[6] = {in.twist_lin_m_s[0], in.twist_lin_m_s[1], in.twist_lin_m_s[2],
                          in.twist_ang_rad_s[0], in.twist_ang_rad_s[1], in.twist_ang_rad_s[2]};
    const double sc[12] = {in.now_s, in.twist_time_s, static_cast<double>(in.dof),
                           static_cast<double>(in.has_qdot), static_cast<double>(in.gripper_events),
                           static_cast<double>(step_budget_.max_units), static_cast<double>(step_budget_.budget_ns),
                           static_cast<double>(st), static_cast<double>(out.flags),
                           static_cast<double>(out.search_units), now.toSec(), static_cast<double>(cycles_)};
    std::string j = "{" + arr("now_s", &sc[0], 1) + "," + arr("twist_time_s", &sc[1], 1) + "," +
                    arr("dof", &sc[2], 1) + "," + arr("has_qdot", &sc[3], 1) + "," +
                    arr("gripper_events", &sc[4], 1) + "," + arr("max_units", &sc[5], 1) + "," +
                    arr("budget_ns", &sc[6], 1) + "," + arr("q", in.q_rad, dof_) + "," +
                    arr("qdot", in.qdot_rad_s, dof_) + "," + arr("twist", tw, 6) + "," +
                    arr("status", &sc[7], 1) + "," + arr("flags", &sc[8], 1) + "," +
                    arr("out", out.qdot_rad_s, dof_) + "," + arr("search_units", &sc[9], 1) + "," +
                    arr("manipulability", &out.manipulability, 1) + "," + arr("ros_time", &sc[10], 1) + "," +
                    arr("cycle", &sc[11], 1);
    const double nf = nonfinite ? 1.0 : 0.0;
    j += "," + arr("nonfinite", &nf, 1) + "}";
    std_msgs::String m;
    m.data = j;
    pub_cycle_.publish(m);
  }
  if (last_diag_.isZero() || (now - last_diag_).toSec() >= 1.0 || now < last_diag_) {
    publish_diagnostics(now, out.flags, st);
    last_diag_ = now;
  }
  if (!timing_file_.empty() && timing_.size() < timing_.capacity())
    timing_.push_back(Timing{start_ns, step_end_ns - start_ns, 0, out.search_units, 0, out.flags, st});
}

void Node::publish_diagnostics(const ros::Time& now, uint32_t flags, pks_status_t st) {
  pks_diagnostics_t d;
  pks_get_diagnostics(ctl_, &d);
  diagnostic_msgs::DiagnosticArray a;
  a.header.stamp = now;
  diagnostic_msgs::DiagnosticStatus s;
  s.name = ros::this_node::getName() + ": predikcs";
  s.hardware_id = info_.name;
  s.level = st != PKS_OK ? diagnostic_msgs::DiagnosticStatus::ERROR
            : (flags & (PKS_FLAG_STALE | PKS_FLAG_OUTSIDE_LIMITS | PKS_FLAG_NEAR_SINGULAR)) ? diagnostic_msgs::DiagnosticStatus::WARN
                                                                                            : diagnostic_msgs::DiagnosticStatus::OK;
  s.message = st != PKS_OK ? pks_status_str(st) : "ok";
  auto kv = [&](const std::string& k, const std::string& v) {
    diagnostic_msgs::KeyValue x;
    x.key = k;
    x.value = v;
    s.values.push_back(x);
  };
  auto u = [](uint64_t x) { return std::to_string(x); };
  kv("status", std::to_string(st));
  kv("flags", std::to_string(flags));
  const char* names[] = {"saturated", "near_singular", "stale", "zero_twist", "no_target", "outside_limits",
                         "accel_limited", "deadline_overrun", "nullspace_scaled", "twist_scaled",
                         "twist_bent"};
  for (int b = 0; b < 11; ++b) kv(std::string("flag_") + names[b], (flags >> b) & 1u ? "1" : "0");
  kv("cycles", u(cycles_));
  kv("steps", u(d.steps));
  kv("rejected_calls", u(d.rejected_calls));
  kv("nan_inputs", u(d.nan_inputs));
  kv("stale_commands", u(d.stale_commands));
  kv("saturations", u(d.saturations));
  kv("near_singular", u(d.near_singular));
  kv("outside_limits", u(d.outside_limits));
  kv("deadline_overruns", u(d.deadline_overruns));
  kv("search_units", u(d.search_units));
  kv("guard_faults", u(d.guard_faults));
  kv("max_call_ns", std::to_string(d.max_call_ns));
  kv("arms_alive", std::to_string(d.arms_alive));
  kv("last_error", pks_status_str(d.last_error));
  double belief[PKS_MAX_GOALS];
  int32_t ng = 0;
  std::string b;
  if (pks_get_belief(ctl_, belief, &ng) == PKS_OK)
    for (int32_t g = 0; g < ng; ++g) b += (g ? "," : "") + shortnum(belief[g]);
  kv("goal_belief", b);
  kv("algorithm", std::to_string(cfg_.algorithm));
  kv("joint_states_refused", u(js_refused_));
  kv("twists_refused_frame", u(frame_refused_));
  kv("no_state_cycles", u(no_state_cycles_));
  kv("missed_ticks", u(missed_ticks_));
  kv("gripper_events", u(gripper_total_));
  kv("last_refusal", last_refusal_);
  a.status.push_back(s);
  pub_diag_.publish(a);
}

void Node::write_timing() const {
  if (timing_file_.empty()) return;
  std::ofstream f(timing_file_);
  f << "start_ns,step_ns,idle_ns,step_units,idle_units,flags,status\n";
  for (const Timing& t : timing_)
    f << t.start_ns << ',' << t.step_ns << ',' << t.idle_ns << ',' << t.step_units << ','
      << t.idle_units << ',' << t.flags << ',' << t.status << '\n';
  ROS_INFO("predikcs_node: %zu cycles of timing written to %s", timing_.size(), timing_file_.c_str());
}

void Node::run() {
  const bool sim = ros::Time::isSimTime();
  if (sched_priority_ > 0) {
    // Every thread of the process (Linux sets it per thread): the loop and roscpp's transport
    // threads, which carry the loop's messages. Refused without CAP_SYS_NICE: a warning.
    struct sched_param sp;
    sp.sched_priority = sched_priority_;
    int set = 0, failed = 0;
    if (DIR* d = opendir("/proc/self/task")) {
      while (struct dirent* e = readdir(d)) {
        if (e->d_name[0] == '.') continue;
        if (sched_setscheduler(static_cast<pid_t>(std::atoi(e->d_name)), SCHED_FIFO, &sp) == 0) ++set;
        else ++failed;
      }
      closedir(d);
    }
    if (failed > 0 || set == 0 || mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
      ROS_WARN("predikcs_node: SCHED_FIFO %d on %d of %d threads, mlockall: %s", sched_priority_, set,
               set + failed, std::strerror(errno));
    else
      ROS_INFO("predikcs_node: SCHED_FIFO priority %d on %d threads, memory locked", sched_priority_, set);
  }
  // Simulated time: wait for the first /clock.
  while (!g_stop && ros::ok() && ros::Time::now().isZero()) {
    ros::spinOnce();
    ros::WallDuration(0.001).sleep();
  }
  t0_ = ros::Time::now();
  const int64_t period_ns = static_cast<int64_t>(std::llround(period_s_ * 1e9));
  int64_t next_ns = monotonic_ns(nullptr);
  ros::Time next_sim = t0_;
  while (!g_stop && ros::ok()) {
    ros::spinOnce();
    if (g_stop || !ros::ok()) break;
    const ros::Time now = ros::Time::now();
    cycle(now);
    // Idle search until idle_margin before the next tick (the port's monotonic clock).
    next_ns += period_ns;
    const int64_t after = monotonic_ns(nullptr);
    if (next_ns < after) {  // the cycle took more than a period: skip ahead, counted
      missed_ticks_ += static_cast<uint64_t>((after - next_ns) / period_ns + 1);
      next_ns += ((after - next_ns) / period_ns + 1) * period_ns;
    }
    if (idle_search_ && have_js_) {
      pks_budget_t idle = {PKS_MAX_BUDGET_UNITS, next_ns - after - idle_margin_ns_};
      int64_t units = 0;
      if (idle.budget_ns > 0 && pks_search(ctl_, &idle, &units) == PKS_OK && !timing_.empty() &&
          !timing_file_.empty()) {
        timing_.back().idle_ns = monotonic_ns(nullptr) - after;
        timing_.back().idle_units = units;
      }
    }
    if (sim) {
      next_sim += ros::Duration(period_s_);
      if (ros::Time::now() < next_sim - ros::Duration(1.0) || ros::Time::now() > next_sim + ros::Duration(1.0))
        next_sim = ros::Time::now() + ros::Duration(period_s_);  // the clock jumped
      while (!g_stop && ros::ok() && ros::Time::now() < next_sim) ros::WallDuration(0.0002).sleep();
    } else {
      struct timespec ts;
      ts.tv_sec = static_cast<time_t>(next_ns / 1000000000);
      ts.tv_nsec = static_cast<long>(next_ns % 1000000000);
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR && !g_stop) {
      }
    }
  }
  // Shutdown: the last command is rest.
  const double zero[PKS_MAX_DOF] = {0};
  publish_command(ros::Time::now(), zero);
  ros::spinOnce();
  ros::WallDuration(0.2).sleep();  // let the transport deliver it
  write_timing();
  ROS_INFO("predikcs_node: stopped after %llu cycles; last command zero",
           static_cast<unsigned long long>(cycles_));
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "predikcs", ros::init_options::NoSigintHandler);
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  ros::NodeHandle nh, pn("~");
  Node node(nh, pn);
  try {
    node.configure();
  } catch (const ParamError& e) {
    const std::string full = e.param.empty() || e.param[0] == '(' ? e.param : pn.resolveName(e.param);
    ROS_FATAL("predikcs_node: parameter %s: %s", full.c_str(), e.what.c_str());
    std::fprintf(stderr, "predikcs_node: parameter %s: %s\n", full.c_str(), e.what.c_str());
    ros::shutdown();
    return 2;
  }
  node.run();
  ros::shutdown();
  return 0;
}
