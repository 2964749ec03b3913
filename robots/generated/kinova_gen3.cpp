// generated from shared/robots/kinova_gen3/GEN3-7DOF-NOVISION_FOR_URDF_ARM_V12.urdf (root base_link, tip end_effector_link) by robots/urdf2cpp.py; do not edit
#include "pks_robots/kinova_gen3.hpp"

#include <limits>

#include "pks/math.hpp"

namespace pks {
namespace robots {
namespace kinova_gen3 {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr const char* kJointNames[kDof] = {
    "joint_1",
    "joint_2",
    "joint_3",
    "joint_4",
    "joint_5",
    "joint_6",
    "joint_7",
};
constexpr ::pks::JointType kJointTypes[kDof] = {
    ::pks::JointType::kContinuous,
    ::pks::JointType::kRevolute,
    ::pks::JointType::kContinuous,
    ::pks::JointType::kRevolute,
    ::pks::JointType::kContinuous,
    ::pks::JointType::kRevolute,
    ::pks::JointType::kContinuous,
};
constexpr double kLower[kDof] = {-kInf, -2.24, -kInf, -2.57, -kInf, -2.09, -kInf};
constexpr double kUpper[kDof] = {kInf, 2.24, kInf, 2.57, kInf, 2.09, kInf};
constexpr double kVelocity[kDof] = {1.3963, 1.3963, 1.3963, 1.3963, 1.2218, 1.2218, 1.2218};

}  // namespace

void fk(const double* q, double* pos, double* rot) {
  double sn[kDof], cs[kDof];
  ::pks::math::sincos_n<kDof>(q, sn, cs);
  const double s0 = sn[0];
  const double c0 = cs[0];
  const double g0_10 = -0.9999999999730151 * s0;
  const double g0_11 = -0.9999999999730151 * c0;
  const double g0_20 = -7.346410206643587e-06 * s0;
  const double g0_21 = -7.346410206643587e-06 * c0;
  const double r1_01 = 3.673205103346574e-06 * s0;
  const double r1_02 = 0.9999999999932537 * s0;
  const double r1_11 = -3.673205103346574e-06 * g0_11 + 7.346410206594026e-06;
  const double r1_12 = -0.9999999999932537 * g0_11 - 2.6984871462320583e-11;
  const double r1_21 = -3.673205103346574e-06 * g0_21 - 0.9999999999662689;
  const double r1_22 = -0.9999999999932537 * g0_21 + 3.673205103247453e-06;
  const double p1_0 = -0.005375 * s0;
  const double p1_1 = 0.005375 * g0_11 - 9.431321423289037e-07;
  const double p1_2 = 0.005375 * g0_21 + 0.28480999999653567;
  const double s1 = sn[1];
  const double c1 = cs[1];
  const double g1_00 = c0 * c1 + r1_01 * s1;
  const double g1_01 = -c0 * s1 + r1_01 * c1;
  const double g1_10 = g0_10 * c1 + r1_11 * s1;
  const double g1_11 = -g0_10 * s1 + r1_11 * c1;
  const double g1_20 = g0_20 * c1 + r1_21 * s1;
  const double g1_21 = -g0_20 * s1 + r1_21 * c1;
  const double r2_01 = -3.673205103346574e-06 * g1_01 - 0.9999999999932537 * r1_02;
  const double r2_02 = 0.9999999999932537 * g1_01 - 3.673205103346574e-06 * r1_02;
  const double r2_11 = -3.673205103346574e-06 * g1_11 - 0.9999999999932537 * r1_12;
  const double r2_12 = 0.9999999999932537 * g1_11 - 3.673205103346574e-06 * r1_12;
  const double r2_21 = -3.673205103346574e-06 * g1_21 - 0.9999999999932537 * r1_22;
  const double r2_22 = 0.9999999999932537 * g1_21 - 3.673205103346574e-06 * r1_22;
  const double p2_0 = p1_0 - 0.21038 * g1_01 - 0.006375 * r1_02;
  const double p2_1 = p1_1 - 0.21038 * g1_11 - 0.006375 * r1_12;
  const double p2_2 = p1_2 - 0.21038 * g1_21 - 0.006375 * r1_22;
  const double s2 = sn[2];
  const double c2 = cs[2];
  const double g2_00 = g1_00 * c2 + r2_01 * s2;
  const double g2_01 = -g1_00 * s2 + r2_01 * c2;
  const double g2_10 = g1_10 * c2 + r2_11 * s2;
  const double g2_11 = -g1_10 * s2 + r2_11 * c2;
  const double g2_20 = g1_20 * c2 + r2_21 * s2;
  const double g2_21 = -g1_20 * s2 + r2_21 * c2;
  const double r3_01 = -3.673205103346574e-06 * g2_01 + 0.9999999999932537 * r2_02;
  const double r3_02 = -0.9999999999932537 * g2_01 - 3.673205103346574e-06 * r2_02;
  const double r3_11 = -3.673205103346574e-06 * g2_11 + 0.9999999999932537 * r2_12;
  const double r3_12 = -0.9999999999932537 * g2_11 - 3.673205103346574e-06 * r2_12;
  const double r3_21 = -3.673205103346574e-06 * g2_21 + 0.9999999999932537 * r2_22;
  const double r3_22 = -0.9999999999932537 * g2_21 - 3.673205103346574e-06 * r2_22;
  const double p3_0 = p2_0 + 0.006375 * g2_01 - 0.21038 * r2_02;
  const double p3_1 = p2_1 + 0.006375 * g2_11 - 0.21038 * r2_12;
  const double p3_2 = p2_2 + 0.006375 * g2_21 - 0.21038 * r2_22;
  const double s3 = sn[3];
  const double c3 = cs[3];
  const double g3_00 = g2_00 * c3 + r3_01 * s3;
  const double g3_01 = -g2_00 * s3 + r3_01 * c3;
  const double g3_10 = g2_10 * c3 + r3_11 * s3;
  const double g3_11 = -g2_10 * s3 + r3_11 * c3;
  const double g3_20 = g2_20 * c3 + r3_21 * s3;
  const double g3_21 = -g2_20 * s3 + r3_21 * c3;
  const double r4_01 = -3.673205103346574e-06 * g3_01 - 0.9999999999932537 * r3_02;
  const double r4_02 = 0.9999999999932537 * g3_01 - 3.673205103346574e-06 * r3_02;
  const double r4_11 = -3.673205103346574e-06 * g3_11 - 0.9999999999932537 * r3_12;
  const double r4_12 = 0.9999999999932537 * g3_11 - 3.673205103346574e-06 * r3_12;
  const double r4_21 = -3.673205103346574e-06 * g3_21 - 0.9999999999932537 * r3_22;
  const double r4_22 = 0.9999999999932537 * g3_21 - 3.673205103346574e-06 * r3_22;
  const double p4_0 = p3_0 - 0.20843 * g3_01 - 0.006375 * r3_02;
  const double p4_1 = p3_1 - 0.20843 * g3_11 - 0.006375 * r3_12;
  const double p4_2 = p3_2 - 0.20843 * g3_21 - 0.006375 * r3_22;
  const double s4 = sn[4];
  const double c4 = cs[4];
  const double g4_00 = g3_00 * c4 + r4_01 * s4;
  const double g4_01 = -g3_00 * s4 + r4_01 * c4;
  const double g4_10 = g3_10 * c4 + r4_11 * s4;
  const double g4_11 = -g3_10 * s4 + r4_11 * c4;
  const double g4_20 = g3_20 * c4 + r4_21 * s4;
  const double g4_21 = -g3_20 * s4 + r4_21 * c4;
  const double r5_00 = g4_00 - 8.2157e-15 * g4_01;
  const double r5_01 = -3.673205103346574e-06 * g4_01 + 0.9999999999932537 * r4_02;
  const double r5_02 = -8.215699999944574e-15 * g4_00 - 0.9999999999932537 * g4_01 - 3.673205103346574e-06 * r4_02;
  const double r5_10 = g4_10 - 8.2157e-15 * g4_11;
  const double r5_11 = -3.673205103346574e-06 * g4_11 + 0.9999999999932537 * r4_12;
  const double r5_12 = -8.215699999944574e-15 * g4_10 - 0.9999999999932537 * g4_11 - 3.673205103346574e-06 * r4_12;
  const double r5_20 = g4_20 - 8.2157e-15 * g4_21;
  const double r5_21 = -3.673205103346574e-06 * g4_21 + 0.9999999999932537 * r4_22;
  const double r5_22 = -8.215699999944574e-15 * g4_20 - 0.9999999999932537 * g4_21 - 3.673205103346574e-06 * r4_22;
  const double p5_0 = p4_0 + 0.00017505 * g4_01 - 0.10593 * r4_02;
  const double p5_1 = p4_1 + 0.00017505 * g4_11 - 0.10593 * r4_12;
  const double p5_2 = p4_2 + 0.00017505 * g4_21 - 0.10593 * r4_22;
  const double s5 = sn[5];
  const double c5 = cs[5];
  const double g5_00 = r5_00 * c5 + r5_01 * s5;
  const double g5_01 = -r5_00 * s5 + r5_01 * c5;
  const double g5_10 = r5_10 * c5 + r5_11 * s5;
  const double g5_11 = -r5_10 * s5 + r5_11 * c5;
  const double g5_20 = r5_20 * c5 + r5_21 * s5;
  const double g5_21 = -r5_20 * s5 + r5_21 * c5;
  const double r6_01 = -3.673205103346574e-06 * g5_01 - 0.9999999999932537 * r5_02;
  const double r6_02 = 0.9999999999932537 * g5_01 - 3.673205103346574e-06 * r5_02;
  const double r6_11 = -3.673205103346574e-06 * g5_11 - 0.9999999999932537 * r5_12;
  const double r6_12 = 0.9999999999932537 * g5_11 - 3.673205103346574e-06 * r5_12;
  const double r6_21 = -3.673205103346574e-06 * g5_21 - 0.9999999999932537 * r5_22;
  const double r6_22 = 0.9999999999932537 * g5_21 - 3.673205103346574e-06 * r5_22;
  const double p6_0 = p5_0 - 0.10593 * g5_01 - 0.00017505 * r5_02;
  const double p6_1 = p5_1 - 0.10593 * g5_11 - 0.00017505 * r5_12;
  const double p6_2 = p5_2 - 0.10593 * g5_21 - 0.00017505 * r5_22;
  const double s6 = sn[6];
  const double c6 = cs[6];
  const double g6_00 = g5_00 * c6 + r6_01 * s6;
  const double g6_01 = -g5_00 * s6 + r6_01 * c6;
  const double g6_10 = g5_10 * c6 + r6_11 * s6;
  const double g6_11 = -g5_10 * s6 + r6_11 * c6;
  const double g6_20 = g5_20 * c6 + r6_21 * s6;
  const double g6_21 = -g5_20 * s6 + r6_21 * c6;
  const double rt_01 = -g6_01 + 3.2310891488651735e-15 * r6_02;
  const double rt_02 = -3.2310891488651735e-15 * g6_01 - r6_02;
  const double rt_11 = -g6_11 + 3.2310891488651735e-15 * r6_12;
  const double rt_12 = -3.2310891488651735e-15 * g6_11 - r6_12;
  const double rt_21 = -g6_21 + 3.2310891488651735e-15 * r6_22;
  const double rt_22 = -3.2310891488651735e-15 * g6_21 - r6_22;
  const double pt_0 = p6_0 - 0.0615250000000001 * r6_02;
  const double pt_1 = p6_1 - 0.0615250000000001 * r6_12;
  const double pt_2 = p6_2 - 0.0615250000000001 * r6_22;
  pos[0] = pt_0;
  pos[1] = pt_1;
  pos[2] = pt_2;
  rot[0] = g6_00;
  rot[1] = g6_10;
  rot[2] = g6_20;
  rot[3] = rt_01;
  rot[4] = rt_11;
  rot[5] = rt_21;
  rot[6] = rt_02;
  rot[7] = rt_12;
  rot[8] = rt_22;
}

void jacobian(const double* q, double* J) {
  double sn[kDof], cs[kDof];
  ::pks::math::sincos_n<kDof>(q, sn, cs);
  const double s0 = sn[0];
  const double c0 = cs[0];
  const double g0_10 = -0.9999999999730151 * s0;
  const double g0_11 = -0.9999999999730151 * c0;
  const double g0_20 = -7.346410206643587e-06 * s0;
  const double g0_21 = -7.346410206643587e-06 * c0;
  const double r1_01 = 3.673205103346574e-06 * s0;
  const double r1_02 = 0.9999999999932537 * s0;
  const double r1_11 = -3.673205103346574e-06 * g0_11 + 7.346410206594026e-06;
  const double r1_12 = -0.9999999999932537 * g0_11 - 2.6984871462320583e-11;
  const double r1_21 = -3.673205103346574e-06 * g0_21 - 0.9999999999662689;
  const double r1_22 = -0.9999999999932537 * g0_21 + 3.673205103247453e-06;
  const double p1_0 = -0.005375 * s0;
  const double p1_1 = 0.005375 * g0_11 - 9.431321423289037e-07;
  const double p1_2 = 0.005375 * g0_21 + 0.28480999999653567;
  const double s1 = sn[1];
  const double c1 = cs[1];
  const double g1_00 = c0 * c1 + r1_01 * s1;
  const double g1_01 = -c0 * s1 + r1_01 * c1;
  const double g1_10 = g0_10 * c1 + r1_11 * s1;
  const double g1_11 = -g0_10 * s1 + r1_11 * c1;
  const double g1_20 = g0_20 * c1 + r1_21 * s1;
  const double g1_21 = -g0_20 * s1 + r1_21 * c1;
  const double r2_01 = -3.673205103346574e-06 * g1_01 - 0.9999999999932537 * r1_02;
  const double r2_02 = 0.9999999999932537 * g1_01 - 3.673205103346574e-06 * r1_02;
  const double r2_11 = -3.673205103346574e-06 * g1_11 - 0.9999999999932537 * r1_12;
  const double r2_12 = 0.9999999999932537 * g1_11 - 3.673205103346574e-06 * r1_12;
  const double r2_21 = -3.673205103346574e-06 * g1_21 - 0.9999999999932537 * r1_22;
  const double r2_22 = 0.9999999999932537 * g1_21 - 3.673205103346574e-06 * r1_22;
  const double p2_0 = p1_0 - 0.21038 * g1_01 - 0.006375 * r1_02;
  const double p2_1 = p1_1 - 0.21038 * g1_11 - 0.006375 * r1_12;
  const double p2_2 = p1_2 - 0.21038 * g1_21 - 0.006375 * r1_22;
  const double s2 = sn[2];
  const double c2 = cs[2];
  const double g2_00 = g1_00 * c2 + r2_01 * s2;
  const double g2_01 = -g1_00 * s2 + r2_01 * c2;
  const double g2_10 = g1_10 * c2 + r2_11 * s2;
  const double g2_11 = -g1_10 * s2 + r2_11 * c2;
  const double g2_20 = g1_20 * c2 + r2_21 * s2;
  const double g2_21 = -g1_20 * s2 + r2_21 * c2;
  const double r3_01 = -3.673205103346574e-06 * g2_01 + 0.9999999999932537 * r2_02;
  const double r3_02 = -0.9999999999932537 * g2_01 - 3.673205103346574e-06 * r2_02;
  const double r3_11 = -3.673205103346574e-06 * g2_11 + 0.9999999999932537 * r2_12;
  const double r3_12 = -0.9999999999932537 * g2_11 - 3.673205103346574e-06 * r2_12;
  const double r3_21 = -3.673205103346574e-06 * g2_21 + 0.9999999999932537 * r2_22;
  const double r3_22 = -0.9999999999932537 * g2_21 - 3.673205103346574e-06 * r2_22;
  const double p3_0 = p2_0 + 0.006375 * g2_01 - 0.21038 * r2_02;
  const double p3_1 = p2_1 + 0.006375 * g2_11 - 0.21038 * r2_12;
  const double p3_2 = p2_2 + 0.006375 * g2_21 - 0.21038 * r2_22;
  const double s3 = sn[3];
  const double c3 = cs[3];
  const double g3_00 = g2_00 * c3 + r3_01 * s3;
  const double g3_01 = -g2_00 * s3 + r3_01 * c3;
  const double g3_10 = g2_10 * c3 + r3_11 * s3;
  const double g3_11 = -g2_10 * s3 + r3_11 * c3;
  const double g3_20 = g2_20 * c3 + r3_21 * s3;
  const double g3_21 = -g2_20 * s3 + r3_21 * c3;
  const double r4_01 = -3.673205103346574e-06 * g3_01 - 0.9999999999932537 * r3_02;
  const double r4_02 = 0.9999999999932537 * g3_01 - 3.673205103346574e-06 * r3_02;
  const double r4_11 = -3.673205103346574e-06 * g3_11 - 0.9999999999932537 * r3_12;
  const double r4_12 = 0.9999999999932537 * g3_11 - 3.673205103346574e-06 * r3_12;
  const double r4_21 = -3.673205103346574e-06 * g3_21 - 0.9999999999932537 * r3_22;
  const double r4_22 = 0.9999999999932537 * g3_21 - 3.673205103346574e-06 * r3_22;
  const double p4_0 = p3_0 - 0.20843 * g3_01 - 0.006375 * r3_02;
  const double p4_1 = p3_1 - 0.20843 * g3_11 - 0.006375 * r3_12;
  const double p4_2 = p3_2 - 0.20843 * g3_21 - 0.006375 * r3_22;
  const double s4 = sn[4];
  const double c4 = cs[4];
  const double g4_00 = g3_00 * c4 + r4_01 * s4;
  const double g4_01 = -g3_00 * s4 + r4_01 * c4;
  const double g4_10 = g3_10 * c4 + r4_11 * s4;
  const double g4_11 = -g3_10 * s4 + r4_11 * c4;
  const double g4_20 = g3_20 * c4 + r4_21 * s4;
  const double g4_21 = -g3_20 * s4 + r4_21 * c4;
  const double r5_00 = g4_00 - 8.2157e-15 * g4_01;
  const double r5_01 = -3.673205103346574e-06 * g4_01 + 0.9999999999932537 * r4_02;
  const double r5_02 = -8.215699999944574e-15 * g4_00 - 0.9999999999932537 * g4_01 - 3.673205103346574e-06 * r4_02;
  const double r5_10 = g4_10 - 8.2157e-15 * g4_11;
  const double r5_11 = -3.673205103346574e-06 * g4_11 + 0.9999999999932537 * r4_12;
  const double r5_12 = -8.215699999944574e-15 * g4_10 - 0.9999999999932537 * g4_11 - 3.673205103346574e-06 * r4_12;
  const double r5_20 = g4_20 - 8.2157e-15 * g4_21;
  const double r5_21 = -3.673205103346574e-06 * g4_21 + 0.9999999999932537 * r4_22;
  const double r5_22 = -8.215699999944574e-15 * g4_20 - 0.9999999999932537 * g4_21 - 3.673205103346574e-06 * r4_22;
  const double p5_0 = p4_0 + 0.00017505 * g4_01 - 0.10593 * r4_02;
  const double p5_1 = p4_1 + 0.00017505 * g4_11 - 0.10593 * r4_12;
  const double p5_2 = p4_2 + 0.00017505 * g4_21 - 0.10593 * r4_22;
  const double s5 = sn[5];
  const double c5 = cs[5];
  const double g5_01 = -r5_00 * s5 + r5_01 * c5;
  const double g5_11 = -r5_10 * s5 + r5_11 * c5;
  const double g5_21 = -r5_20 * s5 + r5_21 * c5;
  const double r6_02 = 0.9999999999932537 * g5_01 - 3.673205103346574e-06 * r5_02;
  const double r6_12 = 0.9999999999932537 * g5_11 - 3.673205103346574e-06 * r5_12;
  const double r6_22 = 0.9999999999932537 * g5_21 - 3.673205103346574e-06 * r5_22;
  const double p6_0 = p5_0 - 0.10593 * g5_01 - 0.00017505 * r5_02;
  const double p6_1 = p5_1 - 0.10593 * g5_11 - 0.00017505 * r5_12;
  const double p6_2 = p5_2 - 0.10593 * g5_21 - 0.00017505 * r5_22;
  const double pt_0 = p6_0 - 0.0615250000000001 * r6_02;
  const double pt_1 = p6_1 - 0.0615250000000001 * r6_12;
  const double pt_2 = p6_2 - 0.0615250000000001 * r6_22;
  const double d0_2 = pt_2 - 0.15643;
  const double d1_0 = pt_0 - p1_0;
  const double d1_1 = pt_1 - p1_1;
  const double d1_2 = pt_2 - p1_2;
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
  J[0] = 7.346410206643587e-06 * d0_2 + 0.9999999999730151 * pt_1;
  J[1] = -0.9999999999730151 * pt_0;
  J[2] = -7.346410206643587e-06 * pt_0;
  J[3] = 0.0;
  J[4] = 7.346410206643587e-06;
  J[5] = -0.9999999999730151;
  J[6] = r1_12 * d1_2 - r1_22 * d1_1;
  J[7] = r1_22 * d1_0 - r1_02 * d1_2;
  J[8] = r1_02 * d1_1 - r1_12 * d1_0;
  J[9] = r1_02;
  J[10] = r1_12;
  J[11] = r1_22;
  J[12] = r2_12 * d2_2 - r2_22 * d2_1;
  J[13] = r2_22 * d2_0 - r2_02 * d2_2;
  J[14] = r2_02 * d2_1 - r2_12 * d2_0;
  J[15] = r2_02;
  J[16] = r2_12;
  J[17] = r2_22;
  J[18] = r3_12 * d3_2 - r3_22 * d3_1;
  J[19] = r3_22 * d3_0 - r3_02 * d3_2;
  J[20] = r3_02 * d3_1 - r3_12 * d3_0;
  J[21] = r3_02;
  J[22] = r3_12;
  J[23] = r3_22;
  J[24] = r4_12 * d4_2 - r4_22 * d4_1;
  J[25] = r4_22 * d4_0 - r4_02 * d4_2;
  J[26] = r4_02 * d4_1 - r4_12 * d4_0;
  J[27] = r4_02;
  J[28] = r4_12;
  J[29] = r4_22;
  J[30] = r5_12 * d5_2 - r5_22 * d5_1;
  J[31] = r5_22 * d5_0 - r5_02 * d5_2;
  J[32] = r5_02 * d5_1 - r5_12 * d5_0;
  J[33] = r5_02;
  J[34] = r5_12;
  J[35] = r5_22;
  J[36] = r6_12 * d6_2 - r6_22 * d6_1;
  J[37] = r6_22 * d6_0 - r6_02 * d6_2;
  J[38] = r6_02 * d6_1 - r6_12 * d6_0;
  J[39] = r6_02;
  J[40] = r6_12;
  J[41] = r6_22;
}

void fk_jacobian(const double* q, double* pos, double* rot, double* J) {
  double sn[kDof], cs[kDof];
  ::pks::math::sincos_n<kDof>(q, sn, cs);
  const double s0 = sn[0];
  const double c0 = cs[0];
  const double g0_10 = -0.9999999999730151 * s0;
  const double g0_11 = -0.9999999999730151 * c0;
  const double g0_20 = -7.346410206643587e-06 * s0;
  const double g0_21 = -7.346410206643587e-06 * c0;
  const double r1_01 = 3.673205103346574e-06 * s0;
  const double r1_02 = 0.9999999999932537 * s0;
  const double r1_11 = -3.673205103346574e-06 * g0_11 + 7.346410206594026e-06;
  const double r1_12 = -0.9999999999932537 * g0_11 - 2.6984871462320583e-11;
  const double r1_21 = -3.673205103346574e-06 * g0_21 - 0.9999999999662689;
  const double r1_22 = -0.9999999999932537 * g0_21 + 3.673205103247453e-06;
  const double p1_0 = -0.005375 * s0;
  const double p1_1 = 0.005375 * g0_11 - 9.431321423289037e-07;
  const double p1_2 = 0.005375 * g0_21 + 0.28480999999653567;
  const double s1 = sn[1];
  const double c1 = cs[1];
  const double g1_00 = c0 * c1 + r1_01 * s1;
  const double g1_01 = -c0 * s1 + r1_01 * c1;
  const double g1_10 = g0_10 * c1 + r1_11 * s1;
  const double g1_11 = -g0_10 * s1 + r1_11 * c1;
  const double g1_20 = g0_20 * c1 + r1_21 * s1;
  const double g1_21 = -g0_20 * s1 + r1_21 * c1;
  const double r2_01 = -3.673205103346574e-06 * g1_01 - 0.9999999999932537 * r1_02;
  const double r2_02 = 0.9999999999932537 * g1_01 - 3.673205103346574e-06 * r1_02;
  const double r2_11 = -3.673205103346574e-06 * g1_11 - 0.9999999999932537 * r1_12;
  const double r2_12 = 0.9999999999932537 * g1_11 - 3.673205103346574e-06 * r1_12;
  const double r2_21 = -3.673205103346574e-06 * g1_21 - 0.9999999999932537 * r1_22;
  const double r2_22 = 0.9999999999932537 * g1_21 - 3.673205103346574e-06 * r1_22;
  const double p2_0 = p1_0 - 0.21038 * g1_01 - 0.006375 * r1_02;
  const double p2_1 = p1_1 - 0.21038 * g1_11 - 0.006375 * r1_12;
  const double p2_2 = p1_2 - 0.21038 * g1_21 - 0.006375 * r1_22;
  const double s2 = sn[2];
  const double c2 = cs[2];
  const double g2_00 = g1_00 * c2 + r2_01 * s2;
  const double g2_01 = -g1_00 * s2 + r2_01 * c2;
  const double g2_10 = g1_10 * c2 + r2_11 * s2;
  const double g2_11 = -g1_10 * s2 + r2_11 * c2;
  const double g2_20 = g1_20 * c2 + r2_21 * s2;
  const double g2_21 = -g1_20 * s2 + r2_21 * c2;
  const double r3_01 = -3.673205103346574e-06 * g2_01 + 0.9999999999932537 * r2_02;
  const double r3_02 = -0.9999999999932537 * g2_01 - 3.673205103346574e-06 * r2_02;
  const double r3_11 = -3.673205103346574e-06 * g2_11 + 0.9999999999932537 * r2_12;
  const double r3_12 = -0.9999999999932537 * g2_11 - 3.673205103346574e-06 * r2_12;
  const double r3_21 = -3.673205103346574e-06 * g2_21 + 0.9999999999932537 * r2_22;
  const double r3_22 = -0.9999999999932537 * g2_21 - 3.673205103346574e-06 * r2_22;
  const double p3_0 = p2_0 + 0.006375 * g2_01 - 0.21038 * r2_02;
  const double p3_1 = p2_1 + 0.006375 * g2_11 - 0.21038 * r2_12;
  const double p3_2 = p2_2 + 0.006375 * g2_21 - 0.21038 * r2_22;
  const double s3 = sn[3];
  const double c3 = cs[3];
  const double g3_00 = g2_00 * c3 + r3_01 * s3;
  const double g3_01 = -g2_00 * s3 + r3_01 * c3;
  const double g3_10 = g2_10 * c3 + r3_11 * s3;
  const double g3_11 = -g2_10 * s3 + r3_11 * c3;
  const double g3_20 = g2_20 * c3 + r3_21 * s3;
  const double g3_21 = -g2_20 * s3 + r3_21 * c3;
  const double r4_01 = -3.673205103346574e-06 * g3_01 - 0.9999999999932537 * r3_02;
  const double r4_02 = 0.9999999999932537 * g3_01 - 3.673205103346574e-06 * r3_02;
  const double r4_11 = -3.673205103346574e-06 * g3_11 - 0.9999999999932537 * r3_12;
  const double r4_12 = 0.9999999999932537 * g3_11 - 3.673205103346574e-06 * r3_12;
  const double r4_21 = -3.673205103346574e-06 * g3_21 - 0.9999999999932537 * r3_22;
  const double r4_22 = 0.9999999999932537 * g3_21 - 3.673205103346574e-06 * r3_22;
  const double p4_0 = p3_0 - 0.20843 * g3_01 - 0.006375 * r3_02;
  const double p4_1 = p3_1 - 0.20843 * g3_11 - 0.006375 * r3_12;
  const double p4_2 = p3_2 - 0.20843 * g3_21 - 0.006375 * r3_22;
  const double s4 = sn[4];
  const double c4 = cs[4];
  const double g4_00 = g3_00 * c4 + r4_01 * s4;
  const double g4_01 = -g3_00 * s4 + r4_01 * c4;
  const double g4_10 = g3_10 * c4 + r4_11 * s4;
  const double g4_11 = -g3_10 * s4 + r4_11 * c4;
  const double g4_20 = g3_20 * c4 + r4_21 * s4;
  const double g4_21 = -g3_20 * s4 + r4_21 * c4;
  const double r5_00 = g4_00 - 8.2157e-15 * g4_01;
  const double r5_01 = -3.673205103346574e-06 * g4_01 + 0.9999999999932537 * r4_02;
  const double r5_02 = -8.215699999944574e-15 * g4_00 - 0.9999999999932537 * g4_01 - 3.673205103346574e-06 * r4_02;
  const double r5_10 = g4_10 - 8.2157e-15 * g4_11;
  const double r5_11 = -3.673205103346574e-06 * g4_11 + 0.9999999999932537 * r4_12;
  const double r5_12 = -8.215699999944574e-15 * g4_10 - 0.9999999999932537 * g4_11 - 3.673205103346574e-06 * r4_12;
  const double r5_20 = g4_20 - 8.2157e-15 * g4_21;
  const double r5_21 = -3.673205103346574e-06 * g4_21 + 0.9999999999932537 * r4_22;
  const double r5_22 = -8.215699999944574e-15 * g4_20 - 0.9999999999932537 * g4_21 - 3.673205103346574e-06 * r4_22;
  const double p5_0 = p4_0 + 0.00017505 * g4_01 - 0.10593 * r4_02;
  const double p5_1 = p4_1 + 0.00017505 * g4_11 - 0.10593 * r4_12;
  const double p5_2 = p4_2 + 0.00017505 * g4_21 - 0.10593 * r4_22;
  const double s5 = sn[5];
  const double c5 = cs[5];
  const double g5_00 = r5_00 * c5 + r5_01 * s5;
  const double g5_01 = -r5_00 * s5 + r5_01 * c5;
  const double g5_10 = r5_10 * c5 + r5_11 * s5;
  const double g5_11 = -r5_10 * s5 + r5_11 * c5;
  const double g5_20 = r5_20 * c5 + r5_21 * s5;
  const double g5_21 = -r5_20 * s5 + r5_21 * c5;
  const double r6_01 = -3.673205103346574e-06 * g5_01 - 0.9999999999932537 * r5_02;
  const double r6_02 = 0.9999999999932537 * g5_01 - 3.673205103346574e-06 * r5_02;
  const double r6_11 = -3.673205103346574e-06 * g5_11 - 0.9999999999932537 * r5_12;
  const double r6_12 = 0.9999999999932537 * g5_11 - 3.673205103346574e-06 * r5_12;
  const double r6_21 = -3.673205103346574e-06 * g5_21 - 0.9999999999932537 * r5_22;
  const double r6_22 = 0.9999999999932537 * g5_21 - 3.673205103346574e-06 * r5_22;
  const double p6_0 = p5_0 - 0.10593 * g5_01 - 0.00017505 * r5_02;
  const double p6_1 = p5_1 - 0.10593 * g5_11 - 0.00017505 * r5_12;
  const double p6_2 = p5_2 - 0.10593 * g5_21 - 0.00017505 * r5_22;
  const double s6 = sn[6];
  const double c6 = cs[6];
  const double g6_00 = g5_00 * c6 + r6_01 * s6;
  const double g6_01 = -g5_00 * s6 + r6_01 * c6;
  const double g6_10 = g5_10 * c6 + r6_11 * s6;
  const double g6_11 = -g5_10 * s6 + r6_11 * c6;
  const double g6_20 = g5_20 * c6 + r6_21 * s6;
  const double g6_21 = -g5_20 * s6 + r6_21 * c6;
  const double rt_01 = -g6_01 + 3.2310891488651735e-15 * r6_02;
  const double rt_02 = -3.2310891488651735e-15 * g6_01 - r6_02;
  const double rt_11 = -g6_11 + 3.2310891488651735e-15 * r6_12;
  const double rt_12 = -3.2310891488651735e-15 * g6_11 - r6_12;
  const double rt_21 = -g6_21 + 3.2310891488651735e-15 * r6_22;
  const double rt_22 = -3.2310891488651735e-15 * g6_21 - r6_22;
  const double pt_0 = p6_0 - 0.0615250000000001 * r6_02;
  const double pt_1 = p6_1 - 0.0615250000000001 * r6_12;
  const double pt_2 = p6_2 - 0.0615250000000001 * r6_22;
  const double d0_2 = pt_2 - 0.15643;
  const double d1_0 = pt_0 - p1_0;
  const double d1_1 = pt_1 - p1_1;
  const double d1_2 = pt_2 - p1_2;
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
  rot[0] = g6_00;
  rot[1] = g6_10;
  rot[2] = g6_20;
  rot[3] = rt_01;
  rot[4] = rt_11;
  rot[5] = rt_21;
  rot[6] = rt_02;
  rot[7] = rt_12;
  rot[8] = rt_22;
  J[0] = 7.346410206643587e-06 * d0_2 + 0.9999999999730151 * pt_1;
  J[1] = -0.9999999999730151 * pt_0;
  J[2] = -7.346410206643587e-06 * pt_0;
  J[3] = 0.0;
  J[4] = 7.346410206643587e-06;
  J[5] = -0.9999999999730151;
  J[6] = r1_12 * d1_2 - r1_22 * d1_1;
  J[7] = r1_22 * d1_0 - r1_02 * d1_2;
  J[8] = r1_02 * d1_1 - r1_12 * d1_0;
  J[9] = r1_02;
  J[10] = r1_12;
  J[11] = r1_22;
  J[12] = r2_12 * d2_2 - r2_22 * d2_1;
  J[13] = r2_22 * d2_0 - r2_02 * d2_2;
  J[14] = r2_02 * d2_1 - r2_12 * d2_0;
  J[15] = r2_02;
  J[16] = r2_12;
  J[17] = r2_22;
  J[18] = r3_12 * d3_2 - r3_22 * d3_1;
  J[19] = r3_22 * d3_0 - r3_02 * d3_2;
  J[20] = r3_02 * d3_1 - r3_12 * d3_0;
  J[21] = r3_02;
  J[22] = r3_12;
  J[23] = r3_22;
  J[24] = r4_12 * d4_2 - r4_22 * d4_1;
  J[25] = r4_22 * d4_0 - r4_02 * d4_2;
  J[26] = r4_02 * d4_1 - r4_12 * d4_0;
  J[27] = r4_02;
  J[28] = r4_12;
  J[29] = r4_22;
  J[30] = r5_12 * d5_2 - r5_22 * d5_1;
  J[31] = r5_22 * d5_0 - r5_02 * d5_2;
  J[32] = r5_02 * d5_1 - r5_12 * d5_0;
  J[33] = r5_02;
  J[34] = r5_12;
  J[35] = r5_22;
  J[36] = r6_12 * d6_2 - r6_22 * d6_1;
  J[37] = r6_22 * d6_0 - r6_02 * d6_2;
  J[38] = r6_02 * d6_1 - r6_12 * d6_0;
  J[39] = r6_02;
  J[40] = r6_12;
  J[41] = r6_22;
}

constexpr ::pks::RobotModel kModel = {
    "kinova_gen3",
    "shared/robots/kinova_gen3/GEN3-7DOF-NOVISION_FOR_URDF_ARM_V12.urdf",
    "base_link",
    "end_effector_link",
    kDof,
    kJointNames,
    kJointTypes,
    kLower,
    kUpper,
    kVelocity,
    &fk,
    &jacobian,
    &fk_jacobian,
};

}  // namespace kinova_gen3
}  // namespace robots
}  // namespace pks
