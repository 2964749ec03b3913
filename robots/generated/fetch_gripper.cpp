// generated from shared/robots/fetch/fetch.urdf (root torso_lift_link, tip gripper_link) by robots/urdf2cpp.py; do not edit
// SPDX-License-Identifier: MIT AND CC-BY-NC-SA-4.0
// The kinematic parameters below come from shared/robots/fetch/fetch.urdf (CC-BY-NC-SA-4.0); see NOTICE.
#include "pks_robots/fetch_gripper.hpp"

#include <limits>

#include "pks/lanes.hpp"
#include "pks/math.hpp"

namespace pks {
namespace robots {
namespace fetch_gripper {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr const char* kJointNames[kDof] = {
    "shoulder_pan_joint",
    "shoulder_lift_joint",
    "upperarm_roll_joint",
    "elbow_flex_joint",
    "forearm_roll_joint",
    "wrist_flex_joint",
    "wrist_roll_joint",
};
constexpr ::pks::JointType kJointTypes[kDof] = {
    ::pks::JointType::kRevolute,
    ::pks::JointType::kRevolute,
    ::pks::JointType::kContinuous,
    ::pks::JointType::kRevolute,
    ::pks::JointType::kContinuous,
    ::pks::JointType::kRevolute,
    ::pks::JointType::kContinuous,
};
constexpr double kLower[kDof] = {-1.6056, -1.221, -kInf, -2.251, -kInf, -2.16, -kInf};
constexpr double kUpper[kDof] = {1.6056, 1.518, kInf, 2.251, kInf, 2.16, kInf};
constexpr double kVelocity[kDof] = {1.256, 1.454, 1.571, 1.521, 1.571, 2.268, 2.268};

}  // namespace

void fk(const double* q, double* pos, double* rot) {
  double sn[kDof], cs[kDof];
  ::pks::math::sincos_n<kDof>(q, sn, cs);
  const double s0 = sn[0];
  const double c0 = cs[0];
  const double p1_0 = 0.117 * c0 + 0.119525;
  const double p1_1 = 0.117 * s0;
  const double s1 = sn[1];
  const double c1 = cs[1];
  const double g1_00 = c0 * c1;
  const double g1_02 = c0 * s1;
  const double g1_10 = s0 * c1;
  const double g1_12 = s0 * s1;
  const double p2_0 = p1_0 + 0.219 * g1_00;
  const double p2_1 = p1_1 + 0.219 * g1_10;
  const double p2_2 = -0.219 * s1 + 0.4085799999999999;
  const double s2 = sn[2];
  const double c2 = cs[2];
  const double g2_01 = -s0 * c2 + g1_02 * s2;
  const double g2_02 = s0 * s2 + g1_02 * c2;
  const double g2_11 = c0 * c2 + g1_12 * s2;
  const double g2_12 = -c0 * s2 + g1_12 * c2;
  const double g2_21 = c1 * s2;
  const double g2_22 = c1 * c2;
  const double p3_0 = p2_0 + 0.133 * g1_00;
  const double p3_1 = p2_1 + 0.133 * g1_10;
  const double p3_2 = p2_2 - 0.133 * s1;
  const double s3 = sn[3];
  const double c3 = cs[3];
  const double g3_00 = g1_00 * c3 - g2_02 * s3;
  const double g3_02 = g1_00 * s3 + g2_02 * c3;
  const double g3_10 = g1_10 * c3 - g2_12 * s3;
  const double g3_12 = g1_10 * s3 + g2_12 * c3;
  const double g3_20 = -s1 * c3 - g2_22 * s3;
  const double g3_22 = -s1 * s3 + g2_22 * c3;
  const double p4_0 = p3_0 + 0.197 * g3_00;
  const double p4_1 = p3_1 + 0.197 * g3_10;
  const double p4_2 = p3_2 + 0.197 * g3_20;
  const double s4 = sn[4];
  const double c4 = cs[4];
  const double g4_01 = g2_01 * c4 + g3_02 * s4;
  const double g4_02 = -g2_01 * s4 + g3_02 * c4;
  const double g4_11 = g2_11 * c4 + g3_12 * s4;
  const double g4_12 = -g2_11 * s4 + g3_12 * c4;
  const double g4_21 = g2_21 * c4 + g3_22 * s4;
  const double g4_22 = -g2_21 * s4 + g3_22 * c4;
  const double p5_0 = p4_0 + 0.1245 * g3_00;
  const double p5_1 = p4_1 + 0.1245 * g3_10;
  const double p5_2 = p4_2 + 0.1245 * g3_20;
  const double s5 = sn[5];
  const double c5 = cs[5];
  const double g5_00 = g3_00 * c5 - g4_02 * s5;
  const double g5_02 = g3_00 * s5 + g4_02 * c5;
  const double g5_10 = g3_10 * c5 - g4_12 * s5;
  const double g5_12 = g3_10 * s5 + g4_12 * c5;
  const double g5_20 = g3_20 * c5 - g4_22 * s5;
  const double g5_22 = g3_20 * s5 + g4_22 * c5;
  const double p6_0 = p5_0 + 0.1385 * g5_00;
  const double p6_1 = p5_1 + 0.1385 * g5_10;
  const double p6_2 = p5_2 + 0.1385 * g5_20;
  const double s6 = sn[6];
  const double c6 = cs[6];
  const double g6_01 = g4_01 * c6 + g5_02 * s6;
  const double g6_02 = -g4_01 * s6 + g5_02 * c6;
  const double g6_11 = g4_11 * c6 + g5_12 * s6;
  const double g6_12 = -g4_11 * s6 + g5_12 * c6;
  const double g6_21 = g4_21 * c6 + g5_22 * s6;
  const double g6_22 = -g4_21 * s6 + g5_22 * c6;
  const double pt_0 = p6_0 + 0.16645 * g5_00;
  const double pt_1 = p6_1 + 0.16645 * g5_10;
  const double pt_2 = p6_2 + 0.16645 * g5_20;
  pos[0] = pt_0;
  pos[1] = pt_1;
  pos[2] = pt_2;
  rot[0] = g5_00;
  rot[1] = g5_10;
  rot[2] = g5_20;
  rot[3] = g6_01;
  rot[4] = g6_11;
  rot[5] = g6_21;
  rot[6] = g6_02;
  rot[7] = g6_12;
  rot[8] = g6_22;
}

void jacobian(const double* q, double* J) {
  double sn[kDof], cs[kDof];
  ::pks::math::sincos_n<kDof>(q, sn, cs);
  const double s0 = sn[0];
  const double c0 = cs[0];
  const double p1_0 = 0.117 * c0 + 0.119525;
  const double p1_1 = 0.117 * s0;
  const double s1 = sn[1];
  const double c1 = cs[1];
  const double g1_00 = c0 * c1;
  const double g1_02 = c0 * s1;
  const double g1_10 = s0 * c1;
  const double g1_12 = s0 * s1;
  const double p2_0 = p1_0 + 0.219 * g1_00;
  const double p2_1 = p1_1 + 0.219 * g1_10;
  const double p2_2 = -0.219 * s1 + 0.4085799999999999;
  const double s2 = sn[2];
  const double c2 = cs[2];
  const double g2_01 = -s0 * c2 + g1_02 * s2;
  const double g2_02 = s0 * s2 + g1_02 * c2;
  const double g2_11 = c0 * c2 + g1_12 * s2;
  const double g2_12 = -c0 * s2 + g1_12 * c2;
  const double g2_21 = c1 * s2;
  const double g2_22 = c1 * c2;
  const double p3_0 = p2_0 + 0.133 * g1_00;
  const double p3_1 = p2_1 + 0.133 * g1_10;
  const double p3_2 = p2_2 - 0.133 * s1;
  const double s3 = sn[3];
  const double c3 = cs[3];
  const double g3_00 = g1_00 * c3 - g2_02 * s3;
  const double g3_02 = g1_00 * s3 + g2_02 * c3;
  const double g3_10 = g1_10 * c3 - g2_12 * s3;
  const double g3_12 = g1_10 * s3 + g2_12 * c3;
  const double g3_20 = -s1 * c3 - g2_22 * s3;
  const double g3_22 = -s1 * s3 + g2_22 * c3;
  const double p4_0 = p3_0 + 0.197 * g3_00;
  const double p4_1 = p3_1 + 0.197 * g3_10;
  const double p4_2 = p3_2 + 0.197 * g3_20;
  const double s4 = sn[4];
  const double c4 = cs[4];
  const double g4_01 = g2_01 * c4 + g3_02 * s4;
  const double g4_02 = -g2_01 * s4 + g3_02 * c4;
  const double g4_11 = g2_11 * c4 + g3_12 * s4;
  const double g4_12 = -g2_11 * s4 + g3_12 * c4;
  const double g4_21 = g2_21 * c4 + g3_22 * s4;
  const double g4_22 = -g2_21 * s4 + g3_22 * c4;
  const double p5_0 = p4_0 + 0.1245 * g3_00;
  const double p5_1 = p4_1 + 0.1245 * g3_10;
  const double p5_2 = p4_2 + 0.1245 * g3_20;
  const double s5 = sn[5];
  const double c5 = cs[5];
  const double g5_00 = g3_00 * c5 - g4_02 * s5;
  const double g5_10 = g3_10 * c5 - g4_12 * s5;
  const double g5_20 = g3_20 * c5 - g4_22 * s5;
  const double p6_0 = p5_0 + 0.1385 * g5_00;
  const double p6_1 = p5_1 + 0.1385 * g5_10;
  const double p6_2 = p5_2 + 0.1385 * g5_20;
  const double pt_0 = p6_0 + 0.16645 * g5_00;
  const double pt_1 = p6_1 + 0.16645 * g5_10;
  const double pt_2 = p6_2 + 0.16645 * g5_20;
  const double d0_0 = pt_0 - 0.119525;
  const double d1_0 = pt_0 - p1_0;
  const double d1_1 = pt_1 - p1_1;
  const double d1_2 = pt_2 - 0.4085799999999999;
  const double d2_0 = pt_0 - p2_0;
  const double d2_1 = pt_1 - p2_1;
  const double d2_2 = pt_2 - p2_2;
  const double d3_0 = pt_0 - p3_0;
  const double d3_1 = pt_1 - p3_1;
  const double d3_2 = pt_2 - p3_2;
  const double d4_0 = pt_0 - p4_0;
  const double d4_1 = pt_1 - p4_1;
  const double d4_2 = pt_2 - p4_2;
  const double d5_0 = pt_0 - p5_0;
  const double d5_1 = pt_1 - p5_1;
  const double d5_2 = pt_2 - p5_2;
  const double d6_0 = pt_0 - p6_0;
  const double d6_1 = pt_1 - p6_1;
  const double d6_2 = pt_2 - p6_2;
  J[0] = -pt_1;
  J[1] = d0_0;
  J[2] = 0.0;
  J[3] = 0.0;
  J[4] = 0.0;
  J[5] = 1.0;
  J[6] = c0 * d1_2;
  J[7] = s0 * d1_2;
  J[8] = -s0 * d1_1 - c0 * d1_0;
  J[9] = -s0;
  J[10] = c0;
  J[11] = 0.0;
  J[12] = g1_10 * d2_2 + s1 * d2_1;
  J[13] = -s1 * d2_0 - g1_00 * d2_2;
  J[14] = g1_00 * d2_1 - g1_10 * d2_0;
  J[15] = g1_00;
  J[16] = g1_10;
  J[17] = -s1;
  J[18] = g2_11 * d3_2 - g2_21 * d3_1;
  J[19] = g2_21 * d3_0 - g2_01 * d3_2;
  J[20] = g2_01 * d3_1 - g2_11 * d3_0;
  J[21] = g2_01;
  J[22] = g2_11;
  J[23] = g2_21;
  J[24] = g3_10 * d4_2 - g3_20 * d4_1;
  J[25] = g3_20 * d4_0 - g3_00 * d4_2;
  J[26] = g3_00 * d4_1 - g3_10 * d4_0;
  J[27] = g3_00;
  J[28] = g3_10;
  J[29] = g3_20;
  J[30] = g4_11 * d5_2 - g4_21 * d5_1;
  J[31] = g4_21 * d5_0 - g4_01 * d5_2;
  J[32] = g4_01 * d5_1 - g4_11 * d5_0;
  J[33] = g4_01;
  J[34] = g4_11;
  J[35] = g4_21;
  J[36] = g5_10 * d6_2 - g5_20 * d6_1;
  J[37] = g5_20 * d6_0 - g5_00 * d6_2;
  J[38] = g5_00 * d6_1 - g5_10 * d6_0;
  J[39] = g5_00;
  J[40] = g5_10;
  J[41] = g5_20;
}

void fk_jacobian(const double* q, double* pos, double* rot, double* J) {
  double sn[kDof], cs[kDof];
  ::pks::math::sincos_n<kDof>(q, sn, cs);
  const double s0 = sn[0];
  const double c0 = cs[0];
  const double p1_0 = 0.117 * c0 + 0.119525;
  const double p1_1 = 0.117 * s0;
  const double s1 = sn[1];
  const double c1 = cs[1];
  const double g1_00 = c0 * c1;
  const double g1_02 = c0 * s1;
  const double g1_10 = s0 * c1;
  const double g1_12 = s0 * s1;
  const double p2_0 = p1_0 + 0.219 * g1_00;
  const double p2_1 = p1_1 + 0.219 * g1_10;
  const double p2_2 = -0.219 * s1 + 0.4085799999999999;
  const double s2 = sn[2];
  const double c2 = cs[2];
  const double g2_01 = -s0 * c2 + g1_02 * s2;
  const double g2_02 = s0 * s2 + g1_02 * c2;
  const double g2_11 = c0 * c2 + g1_12 * s2;
  const double g2_12 = -c0 * s2 + g1_12 * c2;
  const double g2_21 = c1 * s2;
  const double g2_22 = c1 * c2;
  const double p3_0 = p2_0 + 0.133 * g1_00;
  const double p3_1 = p2_1 + 0.133 * g1_10;
  const double p3_2 = p2_2 - 0.133 * s1;
  const double s3 = sn[3];
  const double c3 = cs[3];
  const double g3_00 = g1_00 * c3 - g2_02 * s3;
  const double g3_02 = g1_00 * s3 + g2_02 * c3;
  const double g3_10 = g1_10 * c3 - g2_12 * s3;
  const double g3_12 = g1_10 * s3 + g2_12 * c3;
  const double g3_20 = -s1 * c3 - g2_22 * s3;
  const double g3_22 = -s1 * s3 + g2_22 * c3;
  const double p4_0 = p3_0 + 0.197 * g3_00;
  const double p4_1 = p3_1 + 0.197 * g3_10;
  const double p4_2 = p3_2 + 0.197 * g3_20;
  const double s4 = sn[4];
  const double c4 = cs[4];
  const double g4_01 = g2_01 * c4 + g3_02 * s4;
  const double g4_02 = -g2_01 * s4 + g3_02 * c4;
  const double g4_11 = g2_11 * c4 + g3_12 * s4;
  const double g4_12 = -g2_11 * s4 + g3_12 * c4;
  const double g4_21 = g2_21 * c4 + g3_22 * s4;
  const double g4_22 = -g2_21 * s4 + g3_22 * c4;
  const double p5_0 = p4_0 + 0.1245 * g3_00;
  const double p5_1 = p4_1 + 0.1245 * g3_10;
  const double p5_2 = p4_2 + 0.1245 * g3_20;
  const double s5 = sn[5];
  const double c5 = cs[5];
  const double g5_00 = g3_00 * c5 - g4_02 * s5;
  const double g5_02 = g3_00 * s5 + g4_02 * c5;
  const double g5_10 = g3_10 * c5 - g4_12 * s5;
  const double g5_12 = g3_10 * s5 + g4_12 * c5;
  const double g5_20 = g3_20 * c5 - g4_22 * s5;
  const double g5_22 = g3_20 * s5 + g4_22 * c5;
  const double p6_0 = p5_0 + 0.1385 * g5_00;
  const double p6_1 = p5_1 + 0.1385 * g5_10;
  const double p6_2 = p5_2 + 0.1385 * g5_20;
  const double s6 = sn[6];
  const double c6 = cs[6];
  const double g6_01 = g4_01 * c6 + g5_02 * s6;
  const double g6_02 = -g4_01 * s6 + g5_02 * c6;
  const double g6_11 = g4_11 * c6 + g5_12 * s6;
  const double g6_12 = -g4_11 * s6 + g5_12 * c6;
  const double g6_21 = g4_21 * c6 + g5_22 * s6;
  const double g6_22 = -g4_21 * s6 + g5_22 * c6;
  const double pt_0 = p6_0 + 0.16645 * g5_00;
  const double pt_1 = p6_1 + 0.16645 * g5_10;
  const double pt_2 = p6_2 + 0.16645 * g5_20;
  const double d0_0 = pt_0 - 0.119525;
  const double d1_0 = pt_0 - p1_0;
  const double d1_1 = pt_1 - p1_1;
  const double d1_2 = pt_2 - 0.4085799999999999;
  const double d2_0 = pt_0 - p2_0;
  const double d2_1 = pt_1 - p2_1;
  const double d2_2 = pt_2 - p2_2;
  const double d3_0 = pt_0 - p3_0;
  const double d3_1 = pt_1 - p3_1;
  const double d3_2 = pt_2 - p3_2;
  const double d4_0 = pt_0 - p4_0;
  const double d4_1 = pt_1 - p4_1;
  const double d4_2 = pt_2 - p4_2;
  const double d5_0 = pt_0 - p5_0;
  const double d5_1 = pt_1 - p5_1;
  const double d5_2 = pt_2 - p5_2;
  const double d6_0 = pt_0 - p6_0;
  const double d6_1 = pt_1 - p6_1;
  const double d6_2 = pt_2 - p6_2;
  pos[0] = pt_0;
  pos[1] = pt_1;
  pos[2] = pt_2;
  rot[0] = g5_00;
  rot[1] = g5_10;
  rot[2] = g5_20;
  rot[3] = g6_01;
  rot[4] = g6_11;
  rot[5] = g6_21;
  rot[6] = g6_02;
  rot[7] = g6_12;
  rot[8] = g6_22;
  J[0] = -pt_1;
  J[1] = d0_0;
  J[2] = 0.0;
  J[3] = 0.0;
  J[4] = 0.0;
  J[5] = 1.0;
  J[6] = c0 * d1_2;
  J[7] = s0 * d1_2;
  J[8] = -s0 * d1_1 - c0 * d1_0;
  J[9] = -s0;
  J[10] = c0;
  J[11] = 0.0;
  J[12] = g1_10 * d2_2 + s1 * d2_1;
  J[13] = -s1 * d2_0 - g1_00 * d2_2;
  J[14] = g1_00 * d2_1 - g1_10 * d2_0;
  J[15] = g1_00;
  J[16] = g1_10;
  J[17] = -s1;
  J[18] = g2_11 * d3_2 - g2_21 * d3_1;
  J[19] = g2_21 * d3_0 - g2_01 * d3_2;
  J[20] = g2_01 * d3_1 - g2_11 * d3_0;
  J[21] = g2_01;
  J[22] = g2_11;
  J[23] = g2_21;
  J[24] = g3_10 * d4_2 - g3_20 * d4_1;
  J[25] = g3_20 * d4_0 - g3_00 * d4_2;
  J[26] = g3_00 * d4_1 - g3_10 * d4_0;
  J[27] = g3_00;
  J[28] = g3_10;
  J[29] = g3_20;
  J[30] = g4_11 * d5_2 - g4_21 * d5_1;
  J[31] = g4_21 * d5_0 - g4_01 * d5_2;
  J[32] = g4_01 * d5_1 - g4_11 * d5_0;
  J[33] = g4_01;
  J[34] = g4_11;
  J[35] = g4_21;
  J[36] = g5_10 * d6_2 - g5_20 * d6_1;
  J[37] = g5_20 * d6_0 - g5_00 * d6_2;
  J[38] = g5_00 * d6_1 - g5_10 * d6_0;
  J[39] = g5_00;
  J[40] = g5_10;
  J[41] = g5_20;
}

#if PKS_HAS_LANES
void fk_jacobian_lanes(const double* q, double* pos, double* rot, double* J) {
  double sn[kDof * ::pks::lanes::kLanes], cs[kDof * ::pks::lanes::kLanes];
  ::pks::math::sincos_n<kDof * ::pks::lanes::kLanes>(q, sn, cs);
  const ::pks::lanes::V s0 = ::pks::lanes::load(sn + 0 * ::pks::lanes::kLanes);
  const ::pks::lanes::V c0 = ::pks::lanes::load(cs + 0 * ::pks::lanes::kLanes);
  const ::pks::lanes::V p1_0 = 0.117 * c0 + 0.119525;
  const ::pks::lanes::V p1_1 = 0.117 * s0;
  const ::pks::lanes::V s1 = ::pks::lanes::load(sn + 1 * ::pks::lanes::kLanes);
  const ::pks::lanes::V c1 = ::pks::lanes::load(cs + 1 * ::pks::lanes::kLanes);
  const ::pks::lanes::V g1_00 = c0 * c1;
  const ::pks::lanes::V g1_02 = c0 * s1;
  const ::pks::lanes::V g1_10 = s0 * c1;
  const ::pks::lanes::V g1_12 = s0 * s1;
  const ::pks::lanes::V p2_0 = p1_0 + 0.219 * g1_00;
  const ::pks::lanes::V p2_1 = p1_1 + 0.219 * g1_10;
  const ::pks::lanes::V p2_2 = -0.219 * s1 + 0.4085799999999999;
  const ::pks::lanes::V s2 = ::pks::lanes::load(sn + 2 * ::pks::lanes::kLanes);
  const ::pks::lanes::V c2 = ::pks::lanes::load(cs + 2 * ::pks::lanes::kLanes);
  const ::pks::lanes::V g2_01 = -s0 * c2 + g1_02 * s2;
  const ::pks::lanes::V g2_02 = s0 * s2 + g1_02 * c2;
  const ::pks::lanes::V g2_11 = c0 * c2 + g1_12 * s2;
  const ::pks::lanes::V g2_12 = -c0 * s2 + g1_12 * c2;
  const ::pks::lanes::V g2_21 = c1 * s2;
  const ::pks::lanes::V g2_22 = c1 * c2;
  const ::pks::lanes::V p3_0 = p2_0 + 0.133 * g1_00;
  const ::pks::lanes::V p3_1 = p2_1 + 0.133 * g1_10;
  const ::pks::lanes::V p3_2 = p2_2 - 0.133 * s1;
  const ::pks::lanes::V s3 = ::pks::lanes::load(sn + 3 * ::pks::lanes::kLanes);
  const ::pks::lanes::V c3 = ::pks::lanes::load(cs + 3 * ::pks::lanes::kLanes);
  const ::pks::lanes::V g3_00 = g1_00 * c3 - g2_02 * s3;
  const ::pks::lanes::V g3_02 = g1_00 * s3 + g2_02 * c3;
  const ::pks::lanes::V g3_10 = g1_10 * c3 - g2_12 * s3;
  const ::pks::lanes::V g3_12 = g1_10 * s3 + g2_12 * c3;
  const ::pks::lanes::V g3_20 = -s1 * c3 - g2_22 * s3;
  const ::pks::lanes::V g3_22 = -s1 * s3 + g2_22 * c3;
  const ::pks::lanes::V p4_0 = p3_0 + 0.197 * g3_00;
  const ::pks::lanes::V p4_1 = p3_1 + 0.197 * g3_10;
  const ::pks::lanes::V p4_2 = p3_2 + 0.197 * g3_20;
  const ::pks::lanes::V s4 = ::pks::lanes::load(sn + 4 * ::pks::lanes::kLanes);
  const ::pks::lanes::V c4 = ::pks::lanes::load(cs + 4 * ::pks::lanes::kLanes);
  const ::pks::lanes::V g4_01 = g2_01 * c4 + g3_02 * s4;
  const ::pks::lanes::V g4_02 = -g2_01 * s4 + g3_02 * c4;
  const ::pks::lanes::V g4_11 = g2_11 * c4 + g3_12 * s4;
  const ::pks::lanes::V g4_12 = -g2_11 * s4 + g3_12 * c4;
  const ::pks::lanes::V g4_21 = g2_21 * c4 + g3_22 * s4;
  const ::pks::lanes::V g4_22 = -g2_21 * s4 + g3_22 * c4;
  const ::pks::lanes::V p5_0 = p4_0 + 0.1245 * g3_00;
  const ::pks::lanes::V p5_1 = p4_1 + 0.1245 * g3_10;
  const ::pks::lanes::V p5_2 = p4_2 + 0.1245 * g3_20;
  const ::pks::lanes::V s5 = ::pks::lanes::load(sn + 5 * ::pks::lanes::kLanes);
  const ::pks::lanes::V c5 = ::pks::lanes::load(cs + 5 * ::pks::lanes::kLanes);
  const ::pks::lanes::V g5_00 = g3_00 * c5 - g4_02 * s5;
  const ::pks::lanes::V g5_02 = g3_00 * s5 + g4_02 * c5;
  const ::pks::lanes::V g5_10 = g3_10 * c5 - g4_12 * s5;
  const ::pks::lanes::V g5_12 = g3_10 * s5 + g4_12 * c5;
  const ::pks::lanes::V g5_20 = g3_20 * c5 - g4_22 * s5;
  const ::pks::lanes::V g5_22 = g3_20 * s5 + g4_22 * c5;
  const ::pks::lanes::V p6_0 = p5_0 + 0.1385 * g5_00;
  const ::pks::lanes::V p6_1 = p5_1 + 0.1385 * g5_10;
  const ::pks::lanes::V p6_2 = p5_2 + 0.1385 * g5_20;
  const ::pks::lanes::V s6 = ::pks::lanes::load(sn + 6 * ::pks::lanes::kLanes);
  const ::pks::lanes::V c6 = ::pks::lanes::load(cs + 6 * ::pks::lanes::kLanes);
  const ::pks::lanes::V g6_01 = g4_01 * c6 + g5_02 * s6;
  const ::pks::lanes::V g6_02 = -g4_01 * s6 + g5_02 * c6;
  const ::pks::lanes::V g6_11 = g4_11 * c6 + g5_12 * s6;
  const ::pks::lanes::V g6_12 = -g4_11 * s6 + g5_12 * c6;
  const ::pks::lanes::V g6_21 = g4_21 * c6 + g5_22 * s6;
  const ::pks::lanes::V g6_22 = -g4_21 * s6 + g5_22 * c6;
  const ::pks::lanes::V pt_0 = p6_0 + 0.16645 * g5_00;
  const ::pks::lanes::V pt_1 = p6_1 + 0.16645 * g5_10;
  const ::pks::lanes::V pt_2 = p6_2 + 0.16645 * g5_20;
  const ::pks::lanes::V d0_0 = pt_0 - 0.119525;
  const ::pks::lanes::V d1_0 = pt_0 - p1_0;
  const ::pks::lanes::V d1_1 = pt_1 - p1_1;
  const ::pks::lanes::V d1_2 = pt_2 - 0.4085799999999999;
  const ::pks::lanes::V d2_0 = pt_0 - p2_0;
  const ::pks::lanes::V d2_1 = pt_1 - p2_1;
  const ::pks::lanes::V d2_2 = pt_2 - p2_2;
  const ::pks::lanes::V d3_0 = pt_0 - p3_0;
  const ::pks::lanes::V d3_1 = pt_1 - p3_1;
  const ::pks::lanes::V d3_2 = pt_2 - p3_2;
  const ::pks::lanes::V d4_0 = pt_0 - p4_0;
  const ::pks::lanes::V d4_1 = pt_1 - p4_1;
  const ::pks::lanes::V d4_2 = pt_2 - p4_2;
  const ::pks::lanes::V d5_0 = pt_0 - p5_0;
  const ::pks::lanes::V d5_1 = pt_1 - p5_1;
  const ::pks::lanes::V d5_2 = pt_2 - p5_2;
  const ::pks::lanes::V d6_0 = pt_0 - p6_0;
  const ::pks::lanes::V d6_1 = pt_1 - p6_1;
  const ::pks::lanes::V d6_2 = pt_2 - p6_2;
  ::pks::lanes::store(pos + 0 * ::pks::lanes::kLanes, pt_0);
  ::pks::lanes::store(pos + 1 * ::pks::lanes::kLanes, pt_1);
  ::pks::lanes::store(pos + 2 * ::pks::lanes::kLanes, pt_2);
  ::pks::lanes::store(rot + 0 * ::pks::lanes::kLanes, g5_00);
  ::pks::lanes::store(rot + 1 * ::pks::lanes::kLanes, g5_10);
  ::pks::lanes::store(rot + 2 * ::pks::lanes::kLanes, g5_20);
  ::pks::lanes::store(rot + 3 * ::pks::lanes::kLanes, g6_01);
  ::pks::lanes::store(rot + 4 * ::pks::lanes::kLanes, g6_11);
  ::pks::lanes::store(rot + 5 * ::pks::lanes::kLanes, g6_21);
  ::pks::lanes::store(rot + 6 * ::pks::lanes::kLanes, g6_02);
  ::pks::lanes::store(rot + 7 * ::pks::lanes::kLanes, g6_12);
  ::pks::lanes::store(rot + 8 * ::pks::lanes::kLanes, g6_22);
  ::pks::lanes::store(J + 0 * ::pks::lanes::kLanes, -pt_1);
  ::pks::lanes::store(J + 1 * ::pks::lanes::kLanes, d0_0);
  ::pks::lanes::store(J + 2 * ::pks::lanes::kLanes, ::pks::lanes::splat(0.0));
  ::pks::lanes::store(J + 3 * ::pks::lanes::kLanes, ::pks::lanes::splat(0.0));
  ::pks::lanes::store(J + 4 * ::pks::lanes::kLanes, ::pks::lanes::splat(0.0));
  ::pks::lanes::store(J + 5 * ::pks::lanes::kLanes, ::pks::lanes::splat(1.0));
  ::pks::lanes::store(J + 6 * ::pks::lanes::kLanes, c0 * d1_2);
  ::pks::lanes::store(J + 7 * ::pks::lanes::kLanes, s0 * d1_2);
  ::pks::lanes::store(J + 8 * ::pks::lanes::kLanes, -s0 * d1_1 - c0 * d1_0);
  ::pks::lanes::store(J + 9 * ::pks::lanes::kLanes, -s0);
  ::pks::lanes::store(J + 10 * ::pks::lanes::kLanes, c0);
  ::pks::lanes::store(J + 11 * ::pks::lanes::kLanes, ::pks::lanes::splat(0.0));
  ::pks::lanes::store(J + 12 * ::pks::lanes::kLanes, g1_10 * d2_2 + s1 * d2_1);
  ::pks::lanes::store(J + 13 * ::pks::lanes::kLanes, -s1 * d2_0 - g1_00 * d2_2);
  ::pks::lanes::store(J + 14 * ::pks::lanes::kLanes, g1_00 * d2_1 - g1_10 * d2_0);
  ::pks::lanes::store(J + 15 * ::pks::lanes::kLanes, g1_00);
  ::pks::lanes::store(J + 16 * ::pks::lanes::kLanes, g1_10);
  ::pks::lanes::store(J + 17 * ::pks::lanes::kLanes, -s1);
  ::pks::lanes::store(J + 18 * ::pks::lanes::kLanes, g2_11 * d3_2 - g2_21 * d3_1);
  ::pks::lanes::store(J + 19 * ::pks::lanes::kLanes, g2_21 * d3_0 - g2_01 * d3_2);
  ::pks::lanes::store(J + 20 * ::pks::lanes::kLanes, g2_01 * d3_1 - g2_11 * d3_0);
  ::pks::lanes::store(J + 21 * ::pks::lanes::kLanes, g2_01);
  ::pks::lanes::store(J + 22 * ::pks::lanes::kLanes, g2_11);
  ::pks::lanes::store(J + 23 * ::pks::lanes::kLanes, g2_21);
  ::pks::lanes::store(J + 24 * ::pks::lanes::kLanes, g3_10 * d4_2 - g3_20 * d4_1);
  ::pks::lanes::store(J + 25 * ::pks::lanes::kLanes, g3_20 * d4_0 - g3_00 * d4_2);
  ::pks::lanes::store(J + 26 * ::pks::lanes::kLanes, g3_00 * d4_1 - g3_10 * d4_0);
  ::pks::lanes::store(J + 27 * ::pks::lanes::kLanes, g3_00);
  ::pks::lanes::store(J + 28 * ::pks::lanes::kLanes, g3_10);
  ::pks::lanes::store(J + 29 * ::pks::lanes::kLanes, g3_20);
  ::pks::lanes::store(J + 30 * ::pks::lanes::kLanes, g4_11 * d5_2 - g4_21 * d5_1);
  ::pks::lanes::store(J + 31 * ::pks::lanes::kLanes, g4_21 * d5_0 - g4_01 * d5_2);
  ::pks::lanes::store(J + 32 * ::pks::lanes::kLanes, g4_01 * d5_1 - g4_11 * d5_0);
  ::pks::lanes::store(J + 33 * ::pks::lanes::kLanes, g4_01);
  ::pks::lanes::store(J + 34 * ::pks::lanes::kLanes, g4_11);
  ::pks::lanes::store(J + 35 * ::pks::lanes::kLanes, g4_21);
  ::pks::lanes::store(J + 36 * ::pks::lanes::kLanes, g5_10 * d6_2 - g5_20 * d6_1);
  ::pks::lanes::store(J + 37 * ::pks::lanes::kLanes, g5_20 * d6_0 - g5_00 * d6_2);
  ::pks::lanes::store(J + 38 * ::pks::lanes::kLanes, g5_00 * d6_1 - g5_10 * d6_0);
  ::pks::lanes::store(J + 39 * ::pks::lanes::kLanes, g5_00);
  ::pks::lanes::store(J + 40 * ::pks::lanes::kLanes, g5_10);
  ::pks::lanes::store(J + 41 * ::pks::lanes::kLanes, g5_20);
}
#endif

constexpr ::pks::RobotModel kModel = {
    "fetch_gripper",
    "shared/robots/fetch/fetch.urdf",
    "torso_lift_link",
    "gripper_link",
    kDof,
    kJointNames,
    kJointTypes,
    kLower,
    kUpper,
    kVelocity,
    &fk,
    &jacobian,
    &fk_jacobian,
#if PKS_HAS_LANES
    &fk_jacobian_lanes,
#else
    nullptr,
#endif
};

}  // namespace fetch_gripper
}  // namespace robots
}  // namespace pks
