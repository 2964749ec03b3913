// SPDX-License-Identifier: MIT
// Immutable description of one serial chain, as emitted by robots/urdf2cpp.py.
//
// A RobotModel is const data plus four function pointers to straight-line generated code, so
// it can live in flash (Pinocchio's Model/Data split: the model never changes, the controller
// state is the only thing that does).
//
// Array conventions (shared by every generated robot and by core/):
//   q      joint positions, dof entries, chain order (root to tip), rad or m;
//   pos    tip origin in the root frame, 3 entries, m;
//   rot    tip orientation in the root frame, 3x3, column-major (rot[3*c + r]);
//   J      geometric Jacobian, 6 x dof, column-major (J[6*j + r]); rows vx vy vz wx wy wz,
//          axes of the root frame, reference point at the tip origin (KDL's convention).
// All three are Eigen's default layout, so Eigen::Map<const Eigen::Matrix<...>> reads them
// without a copy.
#pragma once

namespace pks {

enum class JointType : unsigned char {
  kRevolute = 0,    // bounded rotation about the axis
  kContinuous = 1,  // unbounded rotation; lower/upper are -inf/+inf, never a [0, 0] range
  kPrismatic = 2,   // translation along the axis
};

using FkFn = void (*)(const double* q, double* pos, double* rot);
using JacobianFn = void (*)(const double* q, double* J);
using FkJacobianFn = void (*)(const double* q, double* pos, double* rot, double* J);
// fk_jacobian on kLanes joint vectors at once, arrays [entry][kLanes] (pks/lanes.hpp).
using FkJacobianLanesFn = void (*)(const double* q, double* pos, double* rot, double* J);

struct RobotModel {
  const char* name;       // identifier used to choose the robot, e.g. "fetch_gripper"
  const char* source;     // the URDF it was generated from (path as given to the generator)
  const char* root_link;  // frame the pose and Jacobian are expressed in
  const char* tip_link;   // frame whose origin is the Jacobian's reference point
  int dof;                // number of movable joints on the chain
  const char* const* joint_names;  // dof entries
  const JointType* joint_types;    // dof entries
  const double* lower;             // dof entries; -inf for continuous joints
  const double* upper;             // dof entries; +inf for continuous joints
  const double* velocity;          // dof entries; URDF <limit velocity>, rad/s or m/s
  FkFn fk;                         // pose only
  JacobianFn jacobian;             // Jacobian only
  FkJacobianFn fk_jacobian;        // both, sharing the chain products (the hot-loop entry)
  FkJacobianLanesFn fk_jacobian_lanes;  // fk_jacobian for kLanes rollouts side by side; may be null
};

}  // namespace pks
