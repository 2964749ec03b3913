// SPDX-License-Identifier: MIT
// Driver of pks-robot-check: reads joint values from stdin, one pose per line, and prints the
// generated robot's tip pose and Jacobian (format in docs/kinematics.md). Compiled by
// pks-robot-check together with the robot it just generated (namespace pks::robots::checked).
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "pks_robots/checked.hpp"

namespace {

namespace robot = pks::robots::checked;

// Shepperd's method: divide by the largest of 4w^2, 4x^2, 4y^2, 4z^2, never by a small number.
void quaternion(const double* rot, double* xyzw) {
  auto R = [rot](int r, int c) { return rot[3 * c + r]; };
  const double t = R(0, 0) + R(1, 1) + R(2, 2);
  double x, y, z, w;
  if (t >= R(0, 0) && t >= R(1, 1) && t >= R(2, 2)) {
    w = 0.5 * std::sqrt(1.0 + t);
    const double f = 0.25 / w;
    x = (R(2, 1) - R(1, 2)) * f;
    y = (R(0, 2) - R(2, 0)) * f;
    z = (R(1, 0) - R(0, 1)) * f;
  } else if (R(0, 0) >= R(1, 1) && R(0, 0) >= R(2, 2)) {
    x = 0.5 * std::sqrt(1.0 + R(0, 0) - R(1, 1) - R(2, 2));
    const double f = 0.25 / x;
    w = (R(2, 1) - R(1, 2)) * f;
    y = (R(0, 1) + R(1, 0)) * f;
    z = (R(0, 2) + R(2, 0)) * f;
  } else if (R(1, 1) >= R(2, 2)) {
    y = 0.5 * std::sqrt(1.0 - R(0, 0) + R(1, 1) - R(2, 2));
    const double f = 0.25 / y;
    w = (R(0, 2) - R(2, 0)) * f;
    x = (R(0, 1) + R(1, 0)) * f;
    z = (R(1, 2) + R(2, 1)) * f;
  } else {
    z = 0.5 * std::sqrt(1.0 - R(0, 0) - R(1, 1) + R(2, 2));
    const double f = 0.25 / z;
    w = (R(1, 0) - R(0, 1)) * f;
    x = (R(0, 2) + R(2, 0)) * f;
    y = (R(1, 2) + R(2, 1)) * f;
  }
  if (w < 0.0) {
    x = -x;
    y = -y;
    z = -z;
    w = -w;
  }
  if (w == 0.0) w = 0.0;  // no "-0"
  xyzw[0] = x;
  xyzw[1] = y;
  xyzw[2] = z;
  xyzw[3] = w;
}

int fail(long line, const std::string& what) {
  std::fprintf(stderr, "pks-robot-check: stdin line %ld: %s\n", line, what.c_str());
  return 1;
}

}  // namespace

int main() {
  std::string text;
  long lineno = 0;
  double q[robot::kDof];
  while (std::getline(std::cin, text)) {
    ++lineno;
    const char* p = text.c_str();
    int n = 0;
    // Bound: each pass consumes at least one character of the line.
    for (;;) {
      while (*p == ' ' || *p == '\t' || *p == '\r') ++p;
      if (*p == '\0') break;
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(p, &end);
      if (end == p || (*end != '\0' && *end != ' ' && *end != '\t' && *end != '\r')) {
        const char* stop = p;
        while (*stop != '\0' && *stop != ' ' && *stop != '\t' && *stop != '\r') ++stop;
        return fail(lineno, "'" + std::string(p, stop) + "' is not a number");
      }
      if (!std::isfinite(v) || errno == ERANGE) {
        return fail(lineno, "'" + std::string(p, static_cast<const char*>(end)) + "' is not a finite number");
      }
      if (n < robot::kDof) q[n] = v;
      ++n;
      p = end;
    }
    if (n == 0) continue;  // blank line
    if (n != robot::kDof) {
      return fail(lineno, "expected " + std::to_string(robot::kDof) + " joint values, got " +
                              std::to_string(n));
    }
    double pos[3], rot[9], J[6 * robot::kDof], xyzw[4];
    robot::fk_jacobian(q, pos, rot, J);
    quaternion(rot, xyzw);
    std::printf("%.17g %.17g %.17g %.17g %.17g %.17g %.17g", pos[0], pos[1], pos[2], xyzw[0],
                xyzw[1], xyzw[2], xyzw[3]);
    for (int r = 0; r < 6; ++r)
      for (int j = 0; j < robot::kDof; ++j) std::printf(" %.17g", J[6 * j + r]);
    std::printf("\n");
    std::fflush(stdout);
  }
  return 0;
}
