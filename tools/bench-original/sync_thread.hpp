// SPDX-License-Identifier: MIT
// Forced into the authors' config_sample.cpp (g++ -include) by tools/bench-original/run.sh: its
// one-thread-per-rollout launch becomes a plain loop over the same function, the strongest
// build of ../shared/notes/original-implementation.md, without editing their file. Every
// std::thread(f, args...) there runs f(args...) at once; join() does nothing.
#pragma once

#include <functional>
#include <mutex>
#include <thread>
#include <utility>

namespace std {  // a benchmark's shim: their code spells it std::thread
struct pks_sync_thread {
  template <class F, class... A>
  explicit pks_sync_thread(F&& f, A&&... a) {
    std::invoke(std::forward<F>(f), std::forward<A>(a)...);
  }
  void join() {}
};
}  // namespace std

#define thread pks_sync_thread
