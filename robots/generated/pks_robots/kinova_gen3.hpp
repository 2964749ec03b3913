// generated from shared/robots/kinova_gen3/GEN3-7DOF-NOVISION_FOR_URDF_ARM_V12.urdf (root base_link, tip end_effector_link) by robots/urdf2cpp.py; do not edit
// SPDX-License-Identifier: MIT AND BSD-3-Clause
// The kinematic parameters below come from shared/robots/kinova_gen3/GEN3-7DOF-NOVISION_FOR_URDF_ARM_V12.urdf (BSD-3-Clause); see NOTICE.
// Forward kinematics and geometric Jacobian of the chain base_link -> end_effector_link.
// Layouts (pks/robot_model.hpp): q[kDof]; pos[3]; rot 3x3 column-major; J 6 x kDof
// column-major, rows vx vy vz wx wy wz in root axes, reference point at the tip origin.
// Straight-line code without allocation; each call reads all of q before it writes an
// output. Thread-safe (no state).
#pragma once

#include "pks/robot_model.hpp"

namespace pks {
namespace robots {
namespace kinova_gen3 {

constexpr int kDof = 7;

void fk(const double* q, double* pos, double* rot);
void jacobian(const double* q, double* J);
void fk_jacobian(const double* q, double* pos, double* rot, double* J);
// fk_jacobian for kLanes joint vectors at once (pks/lanes.hpp): q[kDof][kLanes],
// pos[3][kLanes], rot[9][kLanes], J[6 * kDof][kLanes]; lane l is fk_jacobian of lane l
// bit for bit.
void fk_jacobian_lanes(const double* q, double* pos, double* rot, double* J);

extern const ::pks::RobotModel kModel;

}  // namespace kinova_gen3
}  // namespace robots
}  // namespace pks
