// SPDX-License-Identifier: MIT
// The closed-loop scenario that runs on the Cortex-M7 firmware and, unchanged, on the host: a
// simulated operator drives the Fetch arm (tip gripper_link) through four goals with PrediKCS
// (mcu profile) searching under a per-cycle unit budget; the arm is pks::plant_step_closed, the
// library's own acceleration-limited plant model. It runs with two configurations: the paper's
// long-horizon preset (the executor off), and the recommended preset PKS_PRESET_PREDIKCS
// (Saturation in the Null Space in the fast path and the rollouts, damped least squares).
//
// Everything the scenario prints is a deterministic function of the library's arithmetic:
// doubles appear as the hex of their bits, so two runs agree line for line exactly when they
// agree bit for bit. Lines starting with '#' are platform facts (measurements), not compared.
#pragma once

#include <cstddef>
#include <cstdint>

namespace pks_scenario {

// The library calls the scenario brackets with Hooks::begin/end (the firmware measures them).
enum class Call : int {
  kConfig = 0,  // pks_config_default
  kInit,        // pks_init
  kGoals,       // pks_set_goals
  kFk,          // pks_fk (the simulated operator's view of the arm)
  kStep,        // pks_step with the cycle's whole search budget
  kFast,        // pks_step with no search budget: the fast path alone
  kUnit,        // pks_search of exactly one unit
  kDiag,        // pks_get_diagnostics
  // The same three calls of the recommended preset's runs (the executor on): measured apart.
  kStepSns,     // pks_step with the cycle's whole search budget
  kFastSns,     // pks_step with no search budget: the fast path alone, executor included
  kUnitSns,     // pks_search of exactly one unit (rollouts through the executor)
  kCount
};
const char* call_name(Call c);

struct Hooks {
  void* ctx;
  void (*emit)(void* ctx, const char* text, std::size_t n);  // scenario output, whole lines
  void (*begin)(void* ctx, Call c);  // right before a bracketed library call (may be null)
  void (*end)(void* ctx, Call c);    // right after it (may be null)
};

struct Settings {
  int cycles = 300;            // control cycles of each run, period 0.1 s (the preset's)
  std::int64_t units = 60;     // search units per cycle
  // Two runs of the same scenario: "B" with one pks_step(budget) per cycle (how a user calls
  // it), "S" with pks_step(no budget) followed by `units` pks_search calls of one unit each
  // (so that the fast path and every unit can be measured alone). The core's search is
  // resumable unit by unit, so both runs must print the same cycle records.
  bool run_budget = true;
  bool run_split = true;
  // Both runs once more with the recommended preset PKS_PRESET_PREDIKCS (the executor on),
  // tagged "b" (budget) and "s" (split) instead of "B" and "S".
  bool run_sns = true;
};

// Runs the scenario in `mem` (at least PKS_CONTROLLER_SIZE_MCU bytes, aligned to
// PKS_CONTROLLER_ALIGN). Returns 0 on success, else the number of failed checks (each one
// printed as a line starting with "FAIL").
int run(const Settings& s, const Hooks& h, void* mem, std::size_t mem_size);

}  // namespace pks_scenario
