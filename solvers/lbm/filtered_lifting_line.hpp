// The filtered lifting-line correction of an actuator line's smoothing error (L.A.
// Martínez-Tossas and C. Meneveau, "Filtered lifting line theory and application to the
// actuator line model", J. Fluid Mech. 863, 269-292, 2019, §5, eqs 5.3-5.8).
//
// A line whose force is spread by a Gaussian of width ε sheds its trailed vorticity with the
// same Gaussian core, so the velocity it induces at the line is that of a filtered lifting line:
// each trailed vortex of strength γ at span position b induces at s, along the lift direction,
//
//   u(s) = -γ / (4π (s - b)) · [1 - exp(-(s - b)² / ε²)]          (the semi-infinite Lamb-Oseen
//                                                                   vortex; 5.6-5.7)
//
// and the whole trailed sheet (γ_k = Γ_k - Γ_(k-1) at the boundaries between elements, the
// discrete dΓ/ds of eq 5.4-5.5) the sum over k. With ε → 0 this is Prandtl's lifting line.
// The line's loads are right when its core is ε_opt ≈ 0.25 chord (Martínez-Tossas, Churchfield
// and Meneveau, Wind Energy 20, 1083-1096, 2017), far below what a lattice can resolve; the
// correction adds u_opt - u_les (eq 5.8) to the velocity sampled at the line, i.e. the downwash
// the line would have with the optimal core minus the one its lattice kernel gives it.
//
// Written with circulation rather than the papers' force per unit length over U (Γ = L'/(ρ U)
// per element), because along a rotor blade U changes by a factor of five.
#pragma once

#include <span>
#include <vector>

namespace rotorcouple::lbm {

// Velocity induced along the lift direction at each station s_i (m/s; negative = downwash for a
// positive loading) by the trailed vorticity of a line of n elements: element k carries
// circulation_m2_s[k] between boundary_m[k] and boundary_m[k + 1] (n + 1 boundaries, increasing;
// the circulation is zero beyond both ends), each trailed vortex with the Gaussian core
// core_width_m[i] as seen from station i. Throws std::invalid_argument on mismatched sizes or a
// non-positive core width.
std::vector<double> filtered_induced_velocity(std::span<const double> station_m,
                                              std::span<const double> boundary_m,
                                              std::span<const double> circulation_m2_s,
                                              std::span<const double> core_width_m);

// u_opt - u_les at each station (eq 5.8): the induced velocity with the optimal core
// (optimal_width_m[i] at station i) minus the one with the lattice kernel's core (les_width_m).
std::vector<double> filtered_lifting_line_correction(std::span<const double> station_m,
                                                     std::span<const double> boundary_m,
                                                     std::span<const double> circulation_m2_s,
                                                     std::span<const double> optimal_width_m,
                                                     double les_width_m);

}  // namespace rotorcouple::lbm
