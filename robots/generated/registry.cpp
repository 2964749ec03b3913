// generated from robots/robots.txt by robots/regen.py; do not edit
// SPDX-License-Identifier: MIT
#include "pks_robots/registry.hpp"

#include "pks_robots/fetch_gripper.hpp"
#include "pks_robots/fetch_wrist.hpp"
#include "pks_robots/kinova_gen3.hpp"

namespace pks {
namespace robots {

const ::pks::RobotModel* const kAll[] = {
    &fetch_gripper::kModel,
    &fetch_wrist::kModel,
    &kinova_gen3::kModel,
};
const int kCount = 3;

namespace {

bool same_name(const char* a, const char* b) {
  // Bound: stops at the first difference or at the NUL that ends both strings.
  while (*a != '\0' && *a == *b) {
    ++a;
    ++b;
  }
  return *a == *b;
}

}  // namespace

const ::pks::RobotModel* find(const char* name) {
  if (name == nullptr) return nullptr;
  for (int i = 0; i < kCount; ++i) {  // bound: kCount
    if (same_name(kAll[i]->name, name)) return kAll[i];
  }
  return nullptr;
}

}  // namespace robots
}  // namespace pks
