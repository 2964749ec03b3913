// SPDX-License-Identifier: MIT
// The scenario file reader. The format is line based (docs/study.md, "Scenario files"):
// one statement per line, tokens separated by blanks, '#' starts a comment.
#include "pks_study/scenario.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "pks_robots/registry.hpp"
#include "pks_study/controllers.hpp"  // config_table_keys
#include "predikcs.h"  // pks_reward_parse, for `weights FILE`

namespace pks_study {

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct Ctx {
  std::string file;
  int line = 0;
  [[noreturn]] void fail(const std::string& what) const {
    throw ScenarioError(file + ":" + std::to_string(line) + ": " + what);
  }
};

std::vector<std::string> tokens(const std::string& raw) {
  std::string s = raw.substr(0, raw.find('#'));
  std::istringstream in(s);
  std::vector<std::string> t;
  std::string w;
  while (in >> w) t.push_back(w);
  return t;
}

double number(const Ctx& c, const std::string& s, const std::string& what) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v))
    c.fail("bad number '" + s + "' for " + what);
  return v;
}

long integer(const Ctx& c, const std::string& s, const std::string& what) {
  const double v = number(c, s, what);
  if (v != std::floor(v) || std::fabs(v) > 1e15) c.fail("'" + s + "' is not an integer (" + what + ")");
  return static_cast<long>(v);
}

void arity(const Ctx& c, const std::vector<std::string>& t, size_t n) {
  if (t.size() != n)
    c.fail("'" + t[0] + "' takes " + std::to_string(n - 1) + " value(s), got " +
           std::to_string(t.size() - 1));
}

bool valid_name(const std::string& s) {
  if (s.empty()) return false;
  for (char ch : s)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.'))
      return false;
  return true;
}

void name_ok(const Ctx& c, const std::string& s, const std::string& what) {
  if (!valid_name(s)) c.fail("bad " + what + " name '" + s + "' (letters, digits, _ - . only)");
}

pks::Mat3 rpy_matrix(double r, double p, double y) {
  // URDF convention: fixed-axis roll-pitch-yaw, R = Rz(yaw) Ry(pitch) Rx(roll).
  const double cr = std::cos(r), sr = std::sin(r), cp = std::cos(p), sp = std::sin(p),
               cy = std::cos(y), sy = std::sin(y);
  pks::Mat3 R;
  R << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return R;
}

struct Parser {
  Scenario sc;
  std::set<std::string> stack;  // include cycle detection
  bool in_task = false;
  Task task;
  int task_line = 0;
  std::string task_file;

  void parse(const std::string& text, const std::string& name, const std::string& dir) {
    if (stack.count(name)) throw ScenarioError(name + ": include cycle");
    if (stack.size() > 16) throw ScenarioError(name + ": includes nested too deeply");
    stack.insert(name);
    Ctx c{name, 0};
    std::istringstream in(text);
    std::string raw;
    bool header = false;
    while (std::getline(in, raw)) {
      ++c.line;
      const std::vector<std::string> t = tokens(raw);
      if (t.empty()) continue;
      if (!header) {
        if (t.size() != 2 || t[0] != "pks-scenario")
          c.fail("the first statement must be 'pks-scenario 1'");
        if (t[1] != "1") c.fail("unsupported scenario format version '" + t[1] + "'");
        header = true;
        continue;
      }
      statement(c, t, dir);
    }
    if (!header) throw ScenarioError(name + ": empty file (expected 'pks-scenario 1')");
    if (in_task) {
      c.line = task_line;
      c.file = task_file;
      c.fail("task '" + task.name + "' has no 'end'");
    }
    stack.erase(name);
  }

  void statement(Ctx& c, const std::vector<std::string>& t, const std::string& dir) {
    const std::string& k = t[0];
    if (in_task) {
      task_statement(c, t);
      return;
    }
    if (k == "include") {
      arity(c, t, 2);
      std::string path = t[1];
      if (!path.empty() && path[0] != '/' && !dir.empty()) path = dir + "/" + path;
      std::ifstream f(path);
      if (!f) c.fail("cannot open included file '" + path + "'");
      std::stringstream ss;
      ss << f.rdbuf();
      const std::string d = path.find('/') == std::string::npos ? "." : path.substr(0, path.rfind('/'));
      parse(ss.str(), path, d);
    } else if (k == "name") {
      if (t.size() < 2) c.fail("'name' needs a value");
      sc.name = join(t, 1);
    } else if (k == "description") {
      if (t.size() < 2) c.fail("'description' needs text");
      sc.description += (sc.description.empty() ? "" : " ") + join(t, 1);
    } else if (k == "robot") {
      arity(c, t, 2);
      if (pks::robots::find(t[1].c_str()) == nullptr) c.fail("unknown robot '" + t[1] + "'");
      sc.robot = t[1];
    } else if (k == "root_offset") {
      arity(c, t, 4);
      for (int i = 0; i < 3; ++i) sc.root_offset(i) = number(c, t[1 + i], "root_offset");
    } else if (k == "start_q") {
      if (t.size() < 2) c.fail("'start_q' needs the joint values");
      sc.start_q.clear();
      for (size_t i = 1; i < t.size(); ++i) sc.start_q.push_back(number(c, t[i], "start_q"));
    } else if (k == "rate") {
      arity(c, t, 3);
      const double hz = number(c, t[2], "rate");
      if (!(hz > 0.0) || hz > 10000.0) c.fail("a rate must be in (0, 10000] Hz");
      if (t[1] == "control") sc.control_hz = hz;
      else if (t[1] == "record") sc.record_hz = hz;
      else if (t[1] == "operator") sc.operator_hz = hz;
      else if (t[1] == "plant") sc.plant_hz = hz;
      else c.fail("unknown rate '" + t[1] + "' (control, record, operator, plant)");
    } else if (k == "accel_limit") {
      arity(c, t, 2);
      sc.accel_limit = positive(c, t[1], k);
    } else if (k == "caps") {
      arity(c, t, 3);
      sc.lin_cap = positive(c, t[1], "caps");
      sc.ang_cap = positive(c, t[2], "caps");
    } else if (k == "budget_steps") {
      arity(c, t, 2);
      sc.budget_steps = integer(c, t[1], k);
      if (sc.budget_steps < 0) c.fail("budget_steps must be >= 0");
    } else if (k == "portion_timeout") {
      arity(c, t, 2);
      sc.portion_timeout_s = positive(c, t[1], k);
    } else if (k == "attempts") {
      arity(c, t, 2);
      sc.attempts = static_cast<int>(integer(c, t[1], k));
      if (sc.attempts < 1 || sc.attempts > 10) c.fail("attempts must be in 1..10");
    } else if (k == "participants") {
      arity(c, t, 2);
      sc.population.participants = static_cast<int>(integer(c, t[1], k));
      if (sc.population.participants < 1 || sc.population.participants > 1000)
        c.fail("participants must be in 1..1000");
    } else if (k == "operator") {
      operator_statement(c, t);
    } else if (k == "pose") {
      pose_statement(c, t);
    } else if (k == "goal") {
      arity(c, t, 2);
      name_ok(c, t[1], "goal");
      if (std::find(sc.goals.begin(), sc.goals.end(), t[1]) != sc.goals.end())
        c.fail("goal '" + t[1] + "' listed twice");
      sc.goals.push_back(t[1]);
    } else if (k == "no_goals") {
      arity(c, t, 1);
      sc.goals.clear();
    } else if (k == "task") {
      arity(c, t, 2);
      name_ok(c, t[1], "task");
      in_task = true;
      task = Task();
      task.name = t[1];
      task_line = c.line;
      task_file = c.file;
    } else if (k == "controller") {
      controller_statement(c, t, dir);
    } else if (k == "no_controller") {
      arity(c, t, 2);
      auto it = std::find_if(sc.controllers.begin(), sc.controllers.end(),
                             [&](const ControllerSpec& s) { return s.label == t[1]; });
      if (it == sc.controllers.end()) c.fail("no controller labelled '" + t[1] + "' to remove");
      sc.controllers.erase(it);
    } else if (k == "end") {
      c.fail("'end' outside a task");
    } else {
      c.fail("unknown statement '" + k + "'");
    }
  }

  static std::string join(const std::vector<std::string>& t, size_t from) {
    std::string s;
    for (size_t i = from; i < t.size(); ++i) s += (i > from ? " " : "") + t[i];
    return s;
  }

  static double positive(const Ctx& c, const std::string& s, const std::string& what) {
    const double v = number(c, s, what);
    if (!(v > 0.0)) c.fail(what + " must be > 0");
    return v;
  }

  void operator_statement(const Ctx& c, const std::vector<std::string>& t) {
    if (t.size() < 3) c.fail("'operator' needs a parameter and a distribution");
    const std::string& key = t[1];
    if (key == "rotate_first") {
      arity(c, t, 3);
      const double v = number(c, t[2], key);
      if (!(v >= 0.0 && v <= 1.0)) c.fail("rotate_first is a probability in [0, 1]");
      sc.population.rotate_first = v;
      return;
    }
    Population& p = sc.population;
    const std::map<std::string, Dist*> dists = {
        {"crossover", &p.crossover}, {"noise", &p.noise},
        {"noise_tau", &p.noise_tau}, {"delay", &p.delay},       {"dwell", &p.dwell},
        {"dead_zone", &p.dead_zone}, {"overshoot", &p.overshoot}, {"tol_pos", &p.tol_pos},
        {"tol_ang", &p.tol_ang},     {"patience", &p.patience}, {"detour", &p.detour}};
    auto it = dists.find(key);
    if (it == dists.end()) c.fail("unknown operator parameter '" + key + "'");
    Dist d;
    if (t[2] == "fixed") {
      arity(c, t, 4);
      d.lo = d.hi = number(c, t[3], key);
    } else if (t[2] == "uniform") {
      arity(c, t, 5);
      d.lo = number(c, t[3], key);
      d.hi = number(c, t[4], key);
      if (!(d.lo <= d.hi)) c.fail("uniform range of '" + key + "' has lo > hi");
    } else {
      c.fail("unknown distribution '" + t[2] + "' (fixed V | uniform LO HI)");
    }
    if (d.lo < 0.0) c.fail("operator parameter '" + key + "' must be >= 0");
    const bool must_be_positive = key == "crossover" || key == "noise_tau" ||
                                  key == "tol_pos" || key == "tol_ang" || key == "patience" ||
                                  key == "detour";
    if (must_be_positive && !(d.lo > 0.0)) c.fail("operator parameter '" + key + "' must be > 0");
    if (key == "dead_zone" && !(d.hi < 1.0)) c.fail("dead_zone must be < 1");
    if (key == "delay" && d.hi > 5.0) c.fail("delay must be <= 5 s");
    *it->second = d;
  }

  void pose_statement(const Ctx& c, const std::vector<std::string>& t) {
    // pose NAME X Y Z ROLL PITCH YAW   (metres, degrees; URDF fixed-axis rpy)
    if (t.size() != 8) c.fail("'pose' takes NAME X Y Z ROLL PITCH YAW (m, degrees)");
    name_ok(c, t[1], "pose");
    NamedPose np;
    np.name = t[1];
    np.line = c.line;
    for (int i = 0; i < 3; ++i) np.world.p(i) = number(c, t[2 + i], "pose position");
    double a[3];
    for (int i = 0; i < 3; ++i) a[i] = number(c, t[5 + i], "pose angle") * kDeg;
    np.world.R = rpy_matrix(a[0], a[1], a[2]);
    for (NamedPose& old : sc.poses)
      if (old.name == np.name) {  // an including file may move a pose: the later one wins
        old = np;
        return;
      }
    sc.poses.push_back(np);
  }

  void controller_statement(const Ctx& c, const std::vector<std::string>& t, const std::string& dir) {
    // controller LABEL KIND [KEY VALUE]...; KEY weights: VALUE is a weights file (docs/tuning.md)
    if (t.size() < 3 || (t.size() - 3) % 2 != 0) c.fail("'controller' takes LABEL KIND [KEY VALUE]...");
    name_ok(c, t[1], "controller");
    ControllerSpec s;
    s.label = t[1];
    s.kind = t[2];
    const auto& kinds = controller_kinds();
    if (std::find(kinds.begin(), kinds.end(), s.kind) == kinds.end())
      c.fail("unknown controller kind '" + s.kind + "'");
    const auto& keys = controller_param_keys();
    for (size_t i = 3; i + 1 < t.size(); i += 2) {
      if (t[i] == "weights") {
        weights_params(c, t[i + 1], dir, &s);
        continue;
      }
      if (std::find(keys.begin(), keys.end(), t[i]) == keys.end())
        c.fail("unknown controller parameter '" + t[i] + "'");
      for (const auto& kv : s.params)
        if (kv.first == t[i]) c.fail("controller parameter '" + t[i] + "' given twice");
      s.params.emplace_back(t[i], number(c, t[i + 1], t[i]));
    }
    for (ControllerSpec& old : sc.controllers)
      if (old.label == s.label) {
        old = s;
        return;
      }
    sc.controllers.push_back(s);
  }

  // `weights FILE` (relative to the scenario file): the four reward parameters of a weights file
  // written by pks-tune, read with the C ABI's parser (capi/src/reward_text.cpp).
  static void weights_params(const Ctx& c, const std::string& file, const std::string& dir,
                             ControllerSpec* s) {
    std::string path = file;
    if (!path.empty() && path[0] != '/' && !dir.empty()) path = dir + "/" + path;
    std::ifstream f(path, std::ios::binary);
    if (!f) c.fail("cannot open weights file '" + path + "'");
    std::stringstream ss;
    ss << f.rdbuf();
    const std::string text = ss.str();
    pks_reward_t r;
    const pks_status_t st = pks_reward_parse(text.data(), text.size(), &r);
    if (st != PKS_OK) c.fail("weights file '" + path + "': " + pks_reward_status(st));
    const std::pair<const char*, double> kv[] = {{"reward_distance", r.distance},
                                                 {"reward_manipulability", r.manipulability},
                                                 {"reward_joint_limit", r.joint_limit},
                                                 {"reward_limit_zone", r.limit_zone_rad}};
    for (const auto& p : kv) {
      for (const auto& old : s->params)
        if (old.first == p.first) c.fail("controller parameter '" + old.first + "' given twice (weights)");
      s->params.emplace_back(p.first, p.second);
    }
  }

  static std::string pks_reward_status(pks_status_t st) {
    switch (st) {
      case PKS_ERR_TEXT_FORMAT: return "not a reward file (header 'pks-reward 1', KEY VALUE lines, numbers)";
      case PKS_ERR_TEXT_KEY: return "an unknown or repeated key";
      case PKS_ERR_TEXT_MISSING: return "a required key is missing";
      case PKS_ERR_NOT_FINITE: return "a value is not finite";
      case PKS_ERR_OUT_OF_RANGE: return "a value is out of range";
      case PKS_ERR_SIZE: return "too large";
      default: return "status " + std::to_string(st);
    }
  }

  void task_statement(const Ctx& c, const std::vector<std::string>& t) {
    const std::string& k = t[0];
    if (k == "end") {
      arity(c, t, 1);
      if (task.portions.empty()) c.fail("task '" + task.name + "' has no portion");
      for (const Portion& p : task.portions)
        if (p.phases.empty()) c.fail("portion '" + p.name + "' has no phase");
      in_task = false;
      for (Task& old : sc.tasks)
        if (old.name == task.name) {
          old = task;
          return;
        }
      sc.tasks.push_back(task);
    } else if (k == "portion") {
      arity(c, t, 2);
      name_ok(c, t[1], "portion");
      task.portions.push_back(Portion{t[1], {}});
    } else if (k == "move" || k == "gripper") {
      if (task.portions.empty()) c.fail("'" + k + "' before the first 'portion'");
      Phase ph;
      if (k == "move") {
        // move PHASE POSE [tol_scale S]
        if (t.size() != 3 && t.size() != 5) c.fail("'move' takes PHASE POSE [tol_scale S]");
        ph.kind = Phase::Kind::kMove;
        name_ok(c, t[1], "phase");
        ph.name = t[1];
        ph.pose = t[2];
        if (t.size() == 5) {
          if (t[3] != "tol_scale") c.fail("unknown 'move' option '" + t[3] + "'");
          ph.tol_scale = positive(c, t[4], "tol_scale");
        }
        pose_refs.emplace_back(ph.pose, c);
      } else {
        // gripper PHASE close|open SECONDS
        arity(c, t, 4);
        ph.kind = Phase::Kind::kGripper;
        name_ok(c, t[1], "phase");
        ph.name = t[1];
        if (t[2] == "close") ph.close = true;
        else if (t[2] == "open") ph.close = false;
        else c.fail("gripper takes 'close' or 'open', got '" + t[2] + "'");
        ph.seconds = number(c, t[3], "gripper seconds");
        if (!(ph.seconds >= 0.0) || ph.seconds > 60.0) c.fail("gripper seconds must be in [0, 60]");
      }
      task.portions.back().phases.push_back(ph);
    } else {
      c.fail("unknown statement '" + k + "' inside task '" + task.name + "'");
    }
  }

  std::vector<std::pair<std::string, Ctx>> pose_refs;

  void finish(const std::string& name) {
    Ctx c{name, 0};
    for (const auto& r : pose_refs)
      if (sc.find_pose(r.first) == nullptr) r.second.fail("undefined pose '" + r.first + "'");
    for (const std::string& g : sc.goals)
      if (sc.find_pose(g) == nullptr) c.fail("goal names an undefined pose '" + g + "'");
    const pks::RobotModel* m = pks::robots::find(sc.robot.c_str());
    if (m == nullptr) c.fail("unknown robot '" + sc.robot + "'");
    if (m->dof != 7) c.fail("robot '" + sc.robot + "' has " + std::to_string(m->dof) + " joints; the study needs 7");
    if (static_cast<int>(sc.start_q.size()) != m->dof)
      c.fail("start_q has " + std::to_string(sc.start_q.size()) + " values; robot '" + sc.robot +
             "' has " + std::to_string(m->dof) + " joints");
    for (int j = 0; j < m->dof; ++j)
      if (sc.start_q[j] < m->lower[j] || sc.start_q[j] > m->upper[j])
        c.fail("start_q joint " + std::to_string(j) + " (" + m->joint_names[j] +
               ") is outside its limits");
    if (sc.tasks.empty()) c.fail("no task defined");
    if (sc.goals.size() > 8) c.fail("at most 8 goals (the controller profile's capacity)");
    if (sc.controllers.empty()) sc.controllers = default_controllers();
    const double rates[] = {sc.control_hz, sc.record_hz, sc.operator_hz};
    const char* names[] = {"control", "record", "operator"};
    for (int i = 0; i < 3; ++i) {
      const double r = sc.plant_hz / rates[i];
      if (std::fabs(r - std::round(r)) > 1e-9 || r < 1.0 - 1e-9)
        c.fail(std::string("the plant rate must be a whole multiple of the ") + names[i] + " rate");
    }
  }
};

}  // namespace

const NamedPose* Scenario::find_pose(const std::string& n) const {
  for (const NamedPose& p : poses)
    if (p.name == n) return &p;
  return nullptr;
}

pks::Pose Scenario::root_pose(const std::string& n) const {
  const NamedPose* p = find_pose(n);
  if (p == nullptr) throw ScenarioError(file + ": undefined pose '" + n + "'");
  pks::Pose out = p->world;
  out.p -= root_offset;
  return out;
}

int Scenario::plant_ticks_per(double hz) const {
  return static_cast<int>(std::lround(plant_hz / hz));
}

const std::vector<std::string>& controller_kinds() {
  static const std::vector<std::string> k = {
      "min-norm", "damped", "gradient-projection", "predikct", "predikcs-short", "predikcs-long",
      "predikcs-on-robot", "ik-target", "min-norm-sns", "damped-sns", "servo-like",
      "predikcs"};
  return k;
}

const std::vector<std::string>& controller_param_keys() {
  static const std::vector<std::string> k = [] {
    // The C ABI's configuration table (capi/config/pks_config_table.h): every row's key.
    std::vector<std::string> keys = config_table_keys();
    // The study's own, and the IK-target controller's (tools/study/src/ik_target.cpp).
    for (const char* own : {"seed_offset", "budget_steps", "ik_lookahead", "ik_gain", "ik_w_smooth",
                            "ik_w_manip", "ik_manip_ref", "ik_iterations"})
      keys.emplace_back(own);
    return keys;
  }();
  return k;
}

std::vector<ControllerSpec> default_controllers() {
  return {{"min-norm", "min-norm", {}},
          {"damped", "damped", {}},
          {"gradient-projection", "gradient-projection", {}},
          {"ik-target", "ik-target", {}},
          {"predikct", "predikct", {}},
          {"predikcs-short", "predikcs-short", {}},
          {"predikcs-long", "predikcs-long", {}}};
}

Scenario parse_scenario(const std::string& text, const std::string& name, const std::string& dir) {
  Parser p;
  p.sc.file = name;
  p.parse(text, name, dir);
  p.finish(name);
  return p.sc;
}

Scenario load_scenario(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw ScenarioError(path + ": cannot open");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string dir = path.find('/') == std::string::npos ? "." : path.substr(0, path.rfind('/'));
  return parse_scenario(ss.str(), path, dir);
}

}  // namespace pks_study
