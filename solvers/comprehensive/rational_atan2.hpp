#pragma once
// atan2 for the blade-element hot loop: the inflow angle phi = atan2(U_P, U_T) of every element
// at every RK4 stage (docs/comprehensive.md §9). The library call costs about as much as the rest
// of the element arithmetic and is opaque to the vectoriser; this one is inline, branch-free
// (selects only) and agrees with std::atan2 to a few units in the last place.
//
// Method (S.L. Moshier, Methods and Programs for Mathematical Functions, 1989, the Cephes atan):
// with a = min(|y|, |x|), b = max(|y|, |x|), atan(a/b) in [0, pi/4] is reduced to |u| <= 0.66 by
// u = (a - b)/(a + b), atan(a/b) = pi/4 + atan(u), when a/b > 0.66; there
//     atan(u) = u + u z P(z)/Q(z),  z = u^2,
// a degree 4/5 rational minimax form (peak relative error 2.6e-18 on [0, 0.66]). The octant and
// quadrant follow from pi/2 - . (|y| > |x|), pi - . (x < 0) and the sign of y. pi/4, pi/2 and pi
// are split into a double and the low part pi_lo = 1.2246e-16, so the reflections lose nothing
// beyond their own rounding. tests/comprehensive/test_rational_atan2.cpp bounds the error against
// std::atan2 over all quadrants and 600 decades of |y/x|: below 4.5e-16 rad (2 ulp at pi).
//
// Finite arguments only. (0, 0) gives 0 with the sign of y (std::atan2 gives pi for x = -0);
// NaN propagates.

#include <cmath>

namespace rotorcouple::comprehensive {

inline double rational_atan2(double y, double x) noexcept {
  constexpr double p0 = -8.750608600031904122785e-1;
  constexpr double p1 = -1.615753718733365076637e1;
  constexpr double p2 = -7.500855792314704667340e1;
  constexpr double p3 = -1.228866684490136173410e2;
  constexpr double p4 = -6.485021904942025371773e1;
  constexpr double q0 = 2.485846490142306297962e1;
  constexpr double q1 = 1.650270098316988542046e2;
  constexpr double q2 = 4.328810604912902668951e2;
  constexpr double q3 = 4.853903996359136964868e2;
  constexpr double q4 = 1.945506571482613964425e2;
  constexpr double pi_hi = 3.141592653589793116;    // the double nearest pi
  constexpr double pi_lo = 1.2246467991473532e-16;  // pi - pi_hi
  const double ax = std::fabs(x);
  const double ay = std::fabs(y);
  const bool steep = ay > ax;  // |y/x| > 1: pi/2 - atan(|x/y|)
  const double a = steep ? ax : ay;
  double b = steep ? ay : ax;
  b = b == 0.0 ? 1.0 : b;  // (0, 0): a = 0 gives 0 (NaN stays NaN)
  const bool mid = a > 0.66 * b;
  const double u = (mid ? a - b : a) / (mid ? a + b : b);
  const double z = u * u;
  const double p = (((p0 * z + p1) * z + p2) * z + p3) * z + p4;
  const double q = ((((z + q0) * z + q1) * z + q2) * z + q3) * z + q4;
  const double core = u * (z * p / q);  // atan(u) - u
  // atan(a/b) = offset + u + core with offset 0 or pi/4 (hi and lo parts).
  const double offset_hi = mid ? 0.25 * pi_hi : 0.0;
  const double offset_lo = mid ? 0.25 * pi_lo : 0.0;
  double r = offset_hi + (u + (core + offset_lo));
  // pi/2 - r and pi - r, the low parts added after the subtraction of the high ones.
  r = steep ? (0.5 * pi_hi - r) + 0.5 * pi_lo : r;
  r = x < 0.0 ? (pi_hi - r) + pi_lo : r;
  return std::copysign(r, y);
}

}  // namespace rotorcouple::comprehensive
