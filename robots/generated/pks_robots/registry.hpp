// generated from robots/robots.txt by robots/regen.py; do not edit
// SPDX-License-Identifier: MIT
// Every generated robot, chosen by name (RobotModel::name).
#pragma once

#include "pks/robot_model.hpp"

namespace pks {
namespace robots {

// kCount entries, in robots/robots.txt order.
extern const ::pks::RobotModel* const kAll[];
extern const int kCount;

// The robot called `name`, or nullptr when there is none (or name is nullptr).
// O(kCount * length of the name); no allocation.
const ::pks::RobotModel* find(const char* name);

}  // namespace robots
}  // namespace pks
