// SPDX-License-Identifier: MIT
// The Voronoi cells of PrediKCS's window (VOO, section 4.1.2): a compact copy of the arms'
// nullspace targets and alive flags, kept beside the arms (~N doubles per slot instead of each
// arm's rollouts' cache lines), and the one question VOO asks of it: does x lie in the best
// arm's cell, closer to its target than to any other alive arm's?
//
// With kLaneScan the copy is also kept blocked, kLanes slots side by side, and the scan takes a
// block at a time (the desktop profile's rollout lanes); each lane computes dist2() of its slot
// with the same operations, so the answer is the scalar scan's. Fixed size, allocation-free.
#pragma once

#include "pks/chain.hpp"
#include "pks/lanes.hpp"

namespace pks {

template <int N, int kSlots, bool kLaneScan>
class VoronoiCells {
 public:
  // Which joints are continuous (their differences wrapped). O(N).
  void init(const Chain<N>& chain) {
    for (int j = 0; j < N; ++j) wrapped_[j] = !chain.bounded(j);  // bound: N joints
  }
  void set_target(int slot, const VecN<N>& target) {
    for (int j = 0; j < N; ++j) cell_[slot][j] = target(j);  // bound: N joints
    if constexpr (kLaneScan)
      for (int j = 0; j < N; ++j)  // bound: N joints
        cell_lanes_[slot / lanes::kLanes][j][slot % lanes::kLanes] = target(j);
  }
  void set_alive(int slot, bool v) {
    live_[slot] = v;
    if constexpr (kLaneScan) live_lanes_[slot / lanes::kLanes][slot % lanes::kLanes] = v ? -1 : 0;
  }

  // Joint-space distance of the cells (continuous joints wrapped), squared. Continuous joints
  // take wrap_angle()'s reduction without its range test (a branch the scan would mispredict
  // about half the time): inside [-pi, pi] it returns d itself or, at +-pi, -+pi, so the square
  // is wrap_angle's. The squares are summed in the order of Eigen's fixed-size squaredNorm()
  // (pairwise halves, lanes::Halves), so the result is Chain::difference(a, b).squaredNorm()
  // bit for bit (tests/core/test_controllers.cpp). Cost: N differences.
  double dist2(const double* a, const double* b) const {
    double sq[N];
    squares(a, b, 0, N, sq);
    return lanes::Halves<0, N>::of(sq);
  }

  // Whether x is in the cell of slot `best` (target best_target): no alive slot other than
  // `best` among the `count` slots of the ring from `first` on is closer to x. lane_scan: take
  // the blocked copy (kLaneScan only; every slot is scanned, the dead ones masked), from the
  // block that found the last x outside the cell: VOO draws its candidates around the same best
  // target, so the same neighbour tends to reject them (the AVX-512 search +4.5%,
  // docs/benchmarks.md; the scalar ring scan asked its last rejecting slot first measured 3%
  // slower, so it keeps its order). The answer does not depend on the order: it holds when no
  // slot is closer. Cost: O(count N), exits at the first closer slot.
  bool in_cell(const VecN<N>& x, const VecN<N>& best_target, int best, int first, int count,
               bool lane_scan) const {
    const double db = dist2(x.data(), best_target.data());
    if constexpr (kLaneScan)
      if (lane_scan) return !any_closer_lanes(x, db, best);
    int s = first;
    for (int i = 0; i < count; ++i) {  // bound: kSlots
      if (s != best && live_[s] && closer_than(x.data(), cell_[s], db)) return false;
      if (++s == kSlots) s = 0;
    }
    return true;
  }

 private:
  void squares(const double* a, const double* b, int j0, int j1, double* sq) const {
    for (int j = j0; j < j1; ++j) sq[j] = square(j, a[j] - b[j]);  // bound: N joints
  }
  // Joint j's term of dist2 for the difference d: a double, or a V of kLanes slots' differences.
  template <class T>
  T square(int j, T d) const {
    if (wrapped_[j]) d = lanes::wrap_reduce(d);
    return d * d;
  }
  // dist2(a, b) < bound, stopping after the first half of the joints when its sum already
  // reaches the bound: the pairwise sum's top split is that half plus the rest, and adding a
  // non-negative number never decreases a sum in rounding, so the answer is the full sum's.
  bool closer_than(const double* a, const double* b, double bound) const {
    constexpr int kHalf = N / 2;
    double sq[N];
    squares(a, b, 0, kHalf, sq);
    const double first = lanes::Halves<0, kHalf>::of(sq);
    if (!(first < bound)) return false;
    squares(a, b, kHalf, N, sq);
    return first + lanes::Halves<kHalf, N - kHalf>::of(sq) < bound;
  }
  // in_cell's scan kLanes slots at a time: whether an alive slot other than `best` is closer to
  // x than db. Which slot is found first does not matter. Cost: kSlots / kLanes blocks of N lane
  // differences, exits at the first closer slot.
  bool any_closer_lanes(const VecN<N>& x, double db, int best) const {
    if constexpr (kLaneScan) {
      constexpr int W = lanes::kLanes;
      int b = hint_block_;  // the block that found a closer slot last time first
      for (int i = 0; i < kBlocks; ++i, b = b + 1 == kBlocks ? 0 : b + 1) {  // bound: kSlots / kLanes
        const lanes::Mask live =
            lanes::load<lanes::Mask>(reinterpret_cast<const double*>(live_lanes_[b]));
        if (lanes::bits(live) == 0u) continue;
        lanes::V sq[N];
        for (int j = 0; j < N; ++j) sq[j] = square(j, x(j) - lanes::load(cell_lanes_[b][j]));  // bound: N
        unsigned closer = lanes::bits(live & (lanes::Halves<0, N>::of(sq) < db));
        if (best >= 0 && best / W == b) closer &= ~(1u << (best % W));
        if (closer != 0u) {
          hint_block_ = b;
          return true;
        }
      }
      return false;
    } else {
      (void)x, (void)db, (void)best;
      return false;
    }
  }

  static constexpr int kBlocks = kLaneScan ? kSlots / lanes::kLanes : 1;
  static_assert(!kLaneScan || kSlots % lanes::kLanes == 0,
                "the slot count must be a multiple of the lane count");
  double cell_[kSlots][N] = {};  // the slots' targets
  bool live_[kSlots] = {};       // the slots' alive flags
  // The same, blocked for the lanes' scan: slot s is lane s % kLanes of block s / kLanes.
  double cell_lanes_[kBlocks][kLaneScan ? N : 1][kLaneScan ? lanes::kLanes : 1] = {};
  std::int64_t live_lanes_[kBlocks][kLaneScan ? lanes::kLanes : 1] = {};
  bool wrapped_[N] = {};  // continuous joints (distances wrapped)
  // The block where the lane scan last found a closer slot (it starts there): only the order of
  // its questions depends on it.
  mutable int hint_block_ = 0;
};

}  // namespace pks
