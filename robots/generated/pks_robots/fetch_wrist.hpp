// generated from shared/robots/fetch/fetch.urdf (root torso_lift_link, tip wrist_roll_link) by robots/urdf2cpp.py; do not edit
// SPDX-License-Identifier: MIT AND CC-BY-NC-SA-4.0
// The kinematic parameters below come from shared/robots/fetch/fetch.urdf (CC-BY-NC-SA-4.0); see NOTICE.
// Forward kinematics and geometric Jacobian of the chain torso_lift_link -> wrist_roll_link.
// Layouts (pks/robot_model.hpp): q[kDof]; pos[3]; rot 3x3 column-major; J 6 x kDof
// column-major, rows vx vy vz wx wy wz in root axes, reference point at the tip origin.
// Straight-line code without allocation; each call reads all of q before it writes an
// output. Thread-safe (no state).
#pragma once

#include "pks/robot_model.hpp"

namespace pks {
namespace robots {
namespace fetch_wrist {

constexpr int kDof = 7;

void fk(const double* q, double* pos, double* rot);
void jacobian(const double* q, double* J);
void fk_jacobian(const double* q, double* pos, double* rot, double* J);
// fk_jacobian for kLanes joint vectors at once (pks/lanes.hpp): q[kDof][kLanes],
// pos[3][kLanes], rot[9][kLanes], J[6 * kDof][kLanes]; lane l is fk_jacobian of lane l
// bit for bit.
void fk_jacobian_lanes(const double* q, double* pos, double* rot, double* J);

extern const ::pks::RobotModel kModel;

}  // namespace fetch_wrist
}  // namespace robots
}  // namespace pks
