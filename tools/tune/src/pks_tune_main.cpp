// SPDX-License-Identifier: MIT
// pks-tune: offline tuning of PrediKCS's reward weights with Ceres (docs/tuning.md).
//
//   pks-tune --train FILE [--train FILE...] [--heldout FILE...] --out DIR [--seed S]
//            [--rounds R] [--participants N] [--jobs J] [--quick] [--no-progress]
//            [--weights FILE] [--date YYYY-MM-DD]
//
// Writes DIR/weights.txt (the weights file, docs/tuning.md), DIR/predikcs_reward_tuned.h (the C
// initialiser for firmware), DIR/training.json and, with held-out scenarios, DIR/report.json
// and DIR/heldout-NAME/ (the study's raw results for both weight sets). --weights FILE skips the
// training and compares FILE's weights with the paper's. --quick: a run of seconds, for tests.
#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "pks_study/cli.hpp"
#include "pks_tune/tune.hpp"

namespace {

void usage() {
  std::fprintf(stderr,
               "usage: pks-tune --train FILE [--train FILE...] [--heldout FILE...] --out DIR [--seed S]\n"
               "                [--rounds R] [--participants N] [--heldout-participants N] [--jobs J]\n"
               "                [--quick] [--no-progress] [--weights FILE] [--date YYYY-MM-DD]\n"
               "                [--outcome-s S] [--arms N] [--max-time S] [--decision-every CYCLES]\n");
}


}  // namespace

int main(int argc, char** argv) {
  pks_tune::TuneOptions opt;
  bool quick = false;
  int rounds = -1, participants = -1;
  pks_study::Args args("pks-tune", argc, argv, usage);
  while (args.next()) {
    const std::string a = args.arg();
    auto value = [&](const char* what) { return args.value(what); };
    auto int_value = [&](const char* what, long lo, long hi) { return args.int_value(what, lo, hi); };
    if (a == "--train") opt.train.push_back(value("--train"));
    else if (a == "--heldout") opt.heldout.push_back(value("--heldout"));
    else if (a == "--out") opt.out = value("--out");
    else if (a == "--weights") opt.weights_in = value("--weights");
    else if (a == "--date") opt.date = value("--date");
    else if (a == "--seed") opt.seed = static_cast<std::uint64_t>(int_value("--seed", 0, 0x7fffffffffffffffL));
    else if (a == "--rounds") rounds = static_cast<int>(int_value("--rounds", 1, 20));
    else if (a == "--participants") participants = static_cast<int>(int_value("--participants", 1, 1000));
    else if (a == "--heldout-participants")
      opt.heldout_participants = static_cast<int>(int_value("--heldout-participants", 1, 1000));
    else if (a == "--jobs") opt.jobs = static_cast<int>(int_value("--jobs", 1, 64));
    else if (a == "--quick") quick = true;
    else if (a == "--outcome-s") opt.outcome_s = static_cast<double>(int_value("--outcome-s", 1, 60));
    else if (a == "--arms") opt.arms = static_cast<int>(int_value("--arms", 2, 256));
    else if (a == "--max-time") opt.max_time_s = static_cast<double>(int_value("--max-time", 2, 3600));
    else if (a == "--decision-every") opt.decision_every = static_cast<int>(int_value("--decision-every", 1, 1000));
    else if (a == "--no-progress") opt.progress = false;
    else if (a == "-h" || a == "--help") {
      usage();
      return 0;
    } else {
      std::fprintf(stderr, "pks-tune: unknown argument '%s'\n", a.c_str());
      usage();
      return 2;
    }
  }
  if (opt.out.empty() || (opt.train.empty() && opt.weights_in.empty())) {
    usage();
    return 2;
  }
  if (quick) pks_tune::set_quick(&opt);
  if (rounds > 0) opt.rounds = rounds;
  if (participants > 0) opt.participants = participants;
  if (!pks_study::make_dirs(opt.out)) {
    std::fprintf(stderr, "pks-tune: cannot create %s\n", opt.out.c_str());
    return 1;
  }
  try {
    if (opt.progress)
      std::fprintf(stderr, "pks-tune: %zu training, %zu held-out scenario(s), seed %llu, %d round(s)%s\n",
                   opt.train.size(), opt.heldout.size(), static_cast<unsigned long long>(opt.seed),
                   opt.weights_in.empty() ? opt.rounds : 0, opt.quick ? ", QUICK" : "");
    const pks_tune::TuneResult r = pks_tune::run_tune(opt);
    std::printf("pks-tune: weights distance %.6g manipulability %.6g joint_limit %.6g limit_zone %.6g -> %s/weights.txt\n",
                r.final.distance, r.final.manipulability, r.final.joint_limit, r.final.limit_zone,
                opt.out.c_str());
    if (!r.heldout.empty()) {
      const auto& P = r.heldout.back();
      std::printf("held-out (%d trials per controller): Local Error paper %.4g [%.4g, %.4g], tuned %.4g [%.4g, %.4g], "
                  "change %+.1f%% [%+.1f%%, %+.1f%%]\n",
                  P.trials, P.le_paper.mean, P.le_paper.lo, P.le_paper.hi, P.le_tuned.mean, P.le_tuned.lo,
                  P.le_tuned.hi, 100 * P.le_change.mean, 100 * P.le_change.lo, 100 * P.le_change.hi);
      std::printf("  High Error Actions paper %.4g [%.4g, %.4g], tuned %.4g [%.4g, %.4g], change %+.1f%% [%+.1f%%, %+.1f%%]\n",
                  P.hea_paper.mean, P.hea_paper.lo, P.hea_paper.hi, P.hea_tuned.mean, P.hea_tuned.lo,
                  P.hea_tuned.hi, 100 * P.hea_change.mean, 100 * P.hea_change.lo, 100 * P.hea_change.hi);
      std::printf("  Path Distance paper %.4g [%.4g, %.4g], tuned %.4g [%.4g, %.4g], change %+.1f%% [%+.1f%%, %+.1f%%]\n",
                  P.path_paper.mean, P.path_paper.lo, P.path_paper.hi, P.path_tuned.mean, P.path_tuned.lo,
                  P.path_tuned.hi, 100 * P.path_change.mean, 100 * P.path_change.lo, 100 * P.path_change.hi);
      std::printf("  report: %s/report.json (%.0f s)\n", opt.out.c_str(), r.wall_s);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\npks-tune: %s\n", e.what());
    return 1;
  }
  return 0;
}
