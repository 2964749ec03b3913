// SPDX-License-Identifier: MIT
// The host twin of the firmware: the same scenario, built with the host compiler in the normal
// build, printing the same lines to stdout. Usage: pks-embedded-host [CYCLES UNITS]
#include <cstdio>
#include <cstdlib>

#include "predikcs.h"
#include "scenario.hpp"

namespace {

alignas(PKS_CONTROLLER_ALIGN) unsigned char g_mem[PKS_CONTROLLER_SIZE_MCU];

void emit(void*, const char* text, std::size_t n) { std::fwrite(text, 1, n, stdout); }

}  // namespace

int main(int argc, char** argv) {
  pks_scenario::Settings s;
  if (argc == 3) {
    s.cycles = std::atoi(argv[1]);
    s.units = std::atoi(argv[2]);
  } else if (argc != 1) {
    std::fprintf(stderr, "usage: %s [CYCLES UNITS]\n", argv[0]);
    return 2;
  }
  const pks_scenario::Hooks h = {nullptr, emit, nullptr, nullptr};
  const int fails = pks_scenario::run(s, h, g_mem, sizeof g_mem);
  return fails == 0 ? 0 : 1;
}
