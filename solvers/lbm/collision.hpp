#pragma once
// Regularized BGK collision with a Smagorinsky subgrid model and Guo forcing, D3Q19.
//
// Storage holds shifted populations fbar_k = f_k - w_k (rho_0 = 1), which keeps the small
// deviations from the rest state at full relative precision in single-precision storage
// (Lehmann, Krause, Amati, Sega, Harting & Gekle, Phys. Rev. E 106, 015308, 2022, Sec. III.A).
//
// Regularized collision (Latt & Chopard, Math. Comput. Simul. 72, 165-168, 2006, Eqs. 7-10):
// the post-collision state is rebuilt from the mass, momentum and momentum-flux moments alone,
//   f_k = w_k [ rho + c_k.j / cs^2 + Q_k : A / (2 cs^4) ],   Q_k = c_k c_k - cs^2 I,
//   A   = Pi_post - rho cs^2 I = rho u u + (1 - omega) Pi_neq + (1 - omega/2)(u F + F u),
// with Pi_neq = sum_k c_k c_k f_k - rho cs^2 I - rho u u. Dropping the non-hydrodynamic (ghost)
// content of f_neq is what keeps the scheme stable for tau -> 1/2, where plain BGK is not.
// Guo forcing (Guo, Zheng & Shi, Phys. Rev. E 65, 046308, 2002, Eqs. 19-20): u = (j + F/2)/rho,
// post-collision momentum j + F, and the source's second moment (1 - omega/2)(uF + Fu); these are
// the moments of BGK+Guo up to second order, so the Chapman-Enskog limit is the same.
// Smagorinsky (Hou, Sterling, Chen & Doolen, Fields Inst. Comm. 6, 151-166, 1996, Eq. 13;
// Malaspinas & Sagaut, J. Fluid Mech. 700, 514-542, 2012): nu_t = (C_s Delta)^2 |S| with
// |S| = sqrt(2 S:S) estimated from Pi_neq = -2 rho cs^2 tau_eff S; solving
// cs^2 (tau_eff - 1/2) = cs^2 (tau - 1/2) + C_s^2 |S| for tau_eff gives, in lattice units,
//   tau_eff = ( tau + sqrt( tau^2 + 18 sqrt(2) C_s^2 |Pi_neq| / rho ) ) / 2,
//   |Pi_neq| = sqrt(Pi_neq : Pi_neq).
//
// Everything is computed in the storage type Real (double or float).

#include <cmath>

#include "solvers/lbm/d3q19.hpp"

namespace rotorcouple::lbm {

#define ROTORCOUPLE_LBM_INLINE [[gnu::always_inline]] inline

template <typename Real>
struct CollisionParameters {
  Real tau = Real(1);                 // molecular relaxation time (lattice units), > 1/2
  Real omega = Real(1);               // 1/tau, used when the subgrid model is off
  Real smagorinsky_factor = Real(0);  // 18 sqrt(2) C_s^2; 0 switches the subgrid model off

  static CollisionParameters make(double tau, double smagorinsky_constant) {
    CollisionParameters p;
    p.tau = static_cast<Real>(tau);
    p.omega = static_cast<Real>(1.0 / tau);
    p.smagorinsky_factor =
        static_cast<Real>(18.0 * std::sqrt(2.0) * smagorinsky_constant * smagorinsky_constant);
    return p;
  }
};

// The 10 moments that determine a regularized state: rho - 1, j, and A = Pi - rho cs^2 I
// (symmetric; diagonal a_xx, a_yy, a_zz and off-diagonal a_xy, a_xz, a_yz).
template <typename Real>
struct HermiteState {
  Real drho, jx, jy, jz, axx, ayy, azz, axy, axz, ayz;
};

// Direction k = c and k+1 = -c share the even part and have opposite odd parts.
template <int K, typename Real>
ROTORCOUPLE_LBM_INLINE void store_pair(Real (&out)[d3q19::kQ], Real even, Real odd) {
  out[K] = even + odd;
  out[K + 1] = even - odd;
}

// fbar_k = w_k [ drho + 3 c_k.j + 4.5 c_k c_k : A - 1.5 tr A ]  (cs^2 = 1/3). Opposite
// directions share the even part and flip the odd part, so each pair costs one add and one sub.
template <typename Real>
ROTORCOUPLE_LBM_INLINE void reconstruct(const HermiteState<Real>& h, Real (&out)[d3q19::kQ]) {
  constexpr Real w0 = Real(d3q19::kWeightRest);
  constexpr Real w1 = Real(d3q19::kWeightAxis);
  constexpr Real w2 = Real(d3q19::kWeightDiagonal);
  const Real base = h.drho - Real(1.5) * (h.axx + h.ayy + h.azz);
  const Real jx3 = Real(3) * h.jx, jy3 = Real(3) * h.jy, jz3 = Real(3) * h.jz;
  const Real axx = Real(4.5) * h.axx, ayy = Real(4.5) * h.ayy, azz = Real(4.5) * h.azz;
  const Real axy = Real(9) * h.axy, axz = Real(9) * h.axz, ayz = Real(9) * h.ayz;
  out[0] = w0 * base;
  store_pair<1>(out, w1 * (base + axx), w1 * jx3);
  store_pair<3>(out, w1 * (base + ayy), w1 * jy3);
  store_pair<5>(out, w1 * (base + azz), w1 * jz3);
  store_pair<7>(out, w2 * (base + axx + ayy + axy), w2 * (jx3 + jy3));
  store_pair<9>(out, w2 * (base + axx + ayy - axy), w2 * (jx3 - jy3));
  store_pair<11>(out, w2 * (base + axx + azz + axz), w2 * (jx3 + jz3));
  store_pair<13>(out, w2 * (base + axx + azz - axz), w2 * (jx3 - jz3));
  store_pair<15>(out, w2 * (base + ayy + azz + ayz), w2 * (jy3 + jz3));
  store_pair<17>(out, w2 * (base + ayy + azz - ayz), w2 * (jy3 - jz3));
}

// Raw moments of shifted populations: drho = sum fbar, j = sum c fbar, M = sum c c fbar
// (returned in the a_** slots; note M = Pi - cs^2 I, not yet A).
template <typename Real>
ROTORCOUPLE_LBM_INLINE HermiteState<Real> raw_moments(const Real (&f)[d3q19::kQ]) {
  const Real s1 = f[1] + f[2], d1 = f[1] - f[2];
  const Real s2 = f[3] + f[4], d2 = f[3] - f[4];
  const Real s3 = f[5] + f[6], d3 = f[5] - f[6];
  const Real s4 = f[7] + f[8], d4 = f[7] - f[8];
  const Real s5 = f[9] + f[10], d5 = f[9] - f[10];
  const Real s6 = f[11] + f[12], d6 = f[11] - f[12];
  const Real s7 = f[13] + f[14], d7 = f[13] - f[14];
  const Real s8 = f[15] + f[16], d8 = f[15] - f[16];
  const Real s9 = f[17] + f[18], d9 = f[17] - f[18];
  HermiteState<Real> m;
  m.drho = f[0] + ((s1 + s2) + (s3 + s4)) + ((s5 + s6) + (s7 + s8)) + s9;
  m.jx = d1 + d4 + d5 + d6 + d7;
  m.jy = d2 + d4 - d5 + d8 + d9;
  m.jz = d3 + d6 - d7 + d8 - d9;
  m.axx = s1 + s4 + s5 + s6 + s7;
  m.ayy = s2 + s4 + s5 + s8 + s9;
  m.azz = s3 + s6 + s7 + s8 + s9;
  m.axy = s4 - s5;
  m.axz = s6 - s7;
  m.ayz = s8 - s9;
  return m;
}

// One cell: incoming shifted populations f, force density F (lattice units, momentum per cell
// per step; ignored unless kForced); returns the post-collision Hermite moments.
template <typename Real, bool kForced, bool kSmagorinsky>
ROTORCOUPLE_LBM_INLINE HermiteState<Real> collide_moments(const Real (&f)[d3q19::kQ],
                                                          const CollisionParameters<Real>& p,
                                                          Real fx, Real fy, Real fz) {
  constexpr Real cs2 = Real(d3q19::kCs2);
  const HermiteState<Real> m = raw_moments(f);
  const Real rho = Real(1) + m.drho;
  const Real inv_rho = Real(1) / rho;
  Real jx = m.jx, jy = m.jy, jz = m.jz;
  if constexpr (kForced) {
    jx += Real(0.5) * fx;
    jy += Real(0.5) * fy;
    jz += Real(0.5) * fz;
  }
  const Real ux = jx * inv_rho, uy = jy * inv_rho, uz = jz * inv_rho;
  // Pi_neq = M - drho cs^2 I - rho u u  (Latt & Chopard 2006, Eq. 8).
  const Real pxx = m.axx - m.drho * cs2 - jx * ux;
  const Real pyy = m.ayy - m.drho * cs2 - jy * uy;
  const Real pzz = m.azz - m.drho * cs2 - jz * uz;
  const Real pxy = m.axy - jx * uy;
  const Real pxz = m.axz - jx * uz;
  const Real pyz = m.ayz - jy * uz;
  Real omega = p.omega;
  if constexpr (kSmagorinsky) {
    const Real norm = std::sqrt(pxx * pxx + pyy * pyy + pzz * pzz +
                                Real(2) * (pxy * pxy + pxz * pxz + pyz * pyz));
    const Real tau_eff =
        Real(0.5) * (p.tau + std::sqrt(p.tau * p.tau + p.smagorinsky_factor * norm * inv_rho));
    omega = Real(1) / tau_eff;
  }
  const Real keep = Real(1) - omega;
  HermiteState<Real> h;
  h.drho = m.drho;
  h.axx = jx * ux + keep * pxx;
  h.ayy = jy * uy + keep * pyy;
  h.azz = jz * uz + keep * pzz;
  h.axy = jx * uy + keep * pxy;
  h.axz = jx * uz + keep * pxz;
  h.ayz = jy * uz + keep * pyz;
  if constexpr (kForced) {
    // Guo source, second moment (1 - omega/2)(u F + F u); first moment: j_post = j_in + F.
    const Real g = Real(1) - Real(0.5) * omega;
    h.axx += g * Real(2) * ux * fx;
    h.ayy += g * Real(2) * uy * fy;
    h.azz += g * Real(2) * uz * fz;
    h.axy += g * (ux * fy + uy * fx);
    h.axz += g * (ux * fz + uz * fx);
    h.ayz += g * (uy * fz + uz * fy);
    h.jx = m.jx + fx;
    h.jy = m.jy + fy;
    h.jz = m.jz + fz;
  } else {
    h.jx = m.jx;
    h.jy = m.jy;
    h.jz = m.jz;
  }
  return h;
}

// collide_moments, rebuilt into post-collision shifted populations out.
template <typename Real, bool kForced, bool kSmagorinsky>
ROTORCOUPLE_LBM_INLINE void collide(const Real (&f)[d3q19::kQ], Real (&out)[d3q19::kQ],
                                    const CollisionParameters<Real>& p, Real fx, Real fy, Real fz) {
  reconstruct(collide_moments<Real, kForced, kSmagorinsky>(f, p, fx, fy, fz), out);
}

// Sponge relaxation of a post-collision state in moment space:
//   f -= sigma (f^eq(rho, u) - f^eq(rho_ref, u_ref))
// with rho, u the post-collision density and velocity (j/rho); kOwnVelocity (a density-only
// layer) takes u_ref = u. Both equilibria are regularized states, so the difference is one more
// set of ten Hermite moments and the sponge folds into the collision of the sponge cells (no
// second pass over their populations). Reference state as plain scalars: the vectoriser
// needs them so.
template <bool kOwnVelocity, typename Real>
ROTORCOUPLE_LBM_INLINE void relax_toward(HermiteState<Real>& h, Real sigma, Real rr, Real ref_x,
                                         Real ref_y, Real ref_z) {
  const Real rho = Real(1) + h.drho;
  const Real inv_rho = Real(1) / rho;
  const Real ux = h.jx * inv_rho, uy = h.jy * inv_rho, uz = h.jz * inv_rho;
  const Real vx = kOwnVelocity ? ux : ref_x;
  const Real vy = kOwnVelocity ? uy : ref_y;
  const Real vz = kOwnVelocity ? uz : ref_z;
  // The equilibrium moments (drho, j, A = rho u u) of both states; h's own A is not used.
  const Real axx = h.jx * ux - rr * vx * vx, ayy = h.jy * uy - rr * vy * vy,
             azz = h.jz * uz - rr * vz * vz;
  const Real axy = h.jx * uy - rr * vx * vy, axz = h.jx * uz - rr * vx * vz,
             ayz = h.jy * uz - rr * vy * vz;
  h.drho -= sigma * (rho - rr);
  h.jx -= sigma * (h.jx - rr * vx);
  h.jy -= sigma * (h.jy - rr * vy);
  h.jz -= sigma * (h.jz - rr * vz);
  h.axx -= sigma * axx;
  h.ayy -= sigma * ayy;
  h.azz -= sigma * azz;
  h.axy -= sigma * axy;
  h.axz -= sigma * axz;
  h.ayz -= sigma * ayz;
}

// Shifted equilibrium fbar_k^eq(rho, u) (second-order Maxwellian, Krueger et al. 2017, Eq. 3.54).
template <typename Real>
ROTORCOUPLE_LBM_INLINE void equilibrium(Real rho, Real ux, Real uy, Real uz,
                                        Real (&out)[d3q19::kQ]) {
  HermiteState<Real> h;
  h.drho = rho - Real(1);
  h.jx = rho * ux;
  h.jy = rho * uy;
  h.jz = rho * uz;
  h.axx = rho * ux * ux;
  h.ayy = rho * uy * uy;
  h.azz = rho * uz * uz;
  h.axy = rho * ux * uy;
  h.axz = rho * ux * uz;
  h.ayz = rho * uy * uz;
  reconstruct(h, out);
}

}  // namespace rotorcouple::lbm
