// SPDX-License-Identifier: MIT
// pks-study: the simulated teleoperation study of the paper's section 4.3 (docs/study.md).
//
//   pks-study --scenario FILE [--participants N] [--seed S] [--jobs J] --out DIR
//             [--no-progress] [--no-report] [--check-ik]
//             [--prediction [--prediction-approach M] [--prediction-switch-ratio R]]
//
// Runs every participant x task x controller, writes the raw results (trials.csv, bins.csv,
// operators.csv, reachability.csv, run.json) into DIR, then runs pks-study-report (beside this
// program) for the table (table.md, table.csv, terminal), summary.json and the figures.
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "pks_study/cli.hpp"
#include "pks_study/sim.hpp"

namespace {

void usage() {
  std::fprintf(stderr,
               "usage: pks-study --scenario FILE [--participants N] [--seed S] [--jobs J] --out DIR\n"
               "                 [--no-progress] [--no-report] [--check-ik]\n"
               "                 [--prediction [--prediction-approach M] [--prediction-switch-ratio R]]\n");
}

std::string self_dir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  buf[n] = 0;
  std::string s(buf);
  return s.substr(0, s.rfind('/'));
}


std::string shell_quote(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario, out;
  pks_study::StudyOptions opt;
  bool report = true, check_only = false;
  pks_study::Args args("pks-study", argc, argv, usage);
  while (args.next()) {
    const std::string a = args.arg();
    auto value = [&](const char* what) { return args.value(what); };
    auto int_value = [&](const char* what, long lo, long hi) { return args.int_value(what, lo, hi); };
    if (a == "--scenario") scenario = value("--scenario");
    else if (a == "--out") out = value("--out");
    else if (a == "--participants") opt.participants = static_cast<int>(int_value("--participants", 1, 1000));
    else if (a == "--seed") opt.seed = static_cast<std::uint64_t>(int_value("--seed", 0, 0x7fffffffffffffffL));
    else if (a == "--jobs") opt.jobs = static_cast<int>(int_value("--jobs", 1, 64));
    else if (a == "--no-progress") opt.progress = false;
    else if (a == "--no-report") report = false;
    else if (a == "--check-ik") check_only = true;
    else if (a == "--prediction") opt.prediction = true;
    else if (a == "--prediction-approach") {
      opt.prediction = true;
      opt.prediction_options.params.gamepad_approach_m = std::atof(value("--prediction-approach").c_str());
    } else if (a == "--prediction-switch-ratio") {
      opt.prediction = true;
      opt.prediction_options.params.gamepad_switch_ratio =
          std::atof(value("--prediction-switch-ratio").c_str());
    }
    else if (a == "-h" || a == "--help") {
      usage();
      return 0;
    } else {
      std::fprintf(stderr, "pks-study: unknown argument '%s'\n", a.c_str());
      usage();
      return 2;
    }
  }
  if (scenario.empty() || (out.empty() && !check_only)) {
    usage();
    return 2;
  }
  try {
    const pks_study::Scenario sc = pks_study::load_scenario(scenario);
    if (check_only) {
      const auto reach = pks_study::check_scenario_reachable(sc, false);
      bool ok = true;
      for (const auto& r : reach) {
        std::printf("  %-16s IK error %.2e after %d start(s)  q = [", r.name.c_str(), r.error, r.starts);
        for (int j = 0; j < 7; ++j) std::printf("%s%.3f", j ? " " : "", r.q(j));
        std::printf("]%s\n", r.error < 1e-6 ? "" : "  UNREACHABLE");
        ok = ok && r.error < 1e-6;
      }
      return ok ? 0 : 1;
    }
    if (!pks_study::make_dirs(out)) {
      std::fprintf(stderr, "pks-study: cannot create %s\n", out.c_str());
      return 1;
    }
    const int np = opt.participants > 0 ? opt.participants : sc.population.participants;
    std::fprintf(stderr,
                 "pks-study: %s: %d participants x %zu tasks x %zu controllers, seed %llu, %d job(s); "
                 "control %.0f Hz, record %.0f Hz, PrediKCS budget %lld rollout steps per cycle\n",
                 sc.file.c_str(), np, sc.tasks.size(), sc.controllers.size(),
                 static_cast<unsigned long long>(opt.seed), opt.jobs, sc.control_hz, sc.record_hz,
                 static_cast<long long>(sc.budget_steps));
    const pks_study::StudyResult r = pks_study::run_study(sc, opt);
    pks_study::write_study(sc, opt, r, out);
    std::fprintf(stderr, "pks-study: %zu trials in %.0f s; raw results in %s\n", r.trials.size(),
                 r.wall_s, out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pks-study: %s\n", e.what());
    return 1;
  }
  if (!report) return 0;
  const std::string cmd = "/usr/bin/python3 " + shell_quote(self_dir() + "/pks-study-report") + " " +
                          shell_quote(out);
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::fprintf(stderr, "pks-study: the report (%s) failed\n", cmd.c_str());
    return 1;
  }
  return 0;
}
