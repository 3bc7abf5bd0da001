#pragma once
// How the CFD's blade elements at an actuator disk account for the finite number of blades at the
// tip and the root (issue 16; docs/tip-treatment.md).
//
// An actuator disk spreads each blade's load over its whole annulus, so the velocity a CFD samples
// at the disk is an annulus mean: it lacks the extra downwash that the blade's own trailed tip
// (and root) vorticity induces at the blade. Two treatments:
//
//  - "lift-factor": the rotor's tip-loss factor (tanh, Prandtl, effective radius; tip_loss.hpp)
//    multiplies the lift at the inflow as sampled. The force on the fluid is the reduced load.
//    What rotorcouple did before issue 16; the outboard angle of attack stays too high, because
//    the inflow that would have lowered it is missing (docs/tip-treatment.md, measurements).
//  - "prandtl-inflow": Prandtl's F read as the ratio of the annulus-mean to the local induced
//    velocity at the blade (Glauert, Aerodynamic Theory vol. IV, 1935, div. L ch. VII §4;
//    Shen, Mikkelsen, Sørensen & Bak, Wind Energy 8, 457, 2005, §2; Leishman, Principles of
//    Helicopter Aerodynamics, 2nd ed. 2006, §3.3, eq. 3.121), applied to the blade's own share of
//    the mean: the section sees
//        v_blade = v_CFD + (1/F - 1) v_own,
//    v_CFD the sampled induced velocity (air velocity minus the free stream, along the disk
//    normal, + down), v_own the annulus-mean induced velocity that the blade's own load p_z
//    induces by the momentum balance of the annulus, p_z = 2 rho v_own |V_inf + v_own n|
//    (Glauert's form; hover: v_own = sqrt(p_z / (2 rho))). Where the CFD gives the momentum
//    value (v_CFD = v_own) this is v_CFD / F; where it does not (the smeared disk edge, the
//    vortex of the disk's own pressure jump), the correction still follows the blade's load
//    and not the CFD's error there. F is Prandtl's tip factor times, with root_loss, his root
//    factor at the root cutout (tip_loss.hpp), at the helix angle of the blade's own wake,
//    atan((V_n + v_own) / U_T); v_blade is found by a scalar root solve per section. The lift is
//    not scaled: the fluid receives the blade's whole load, which is itself reduced at the tip by
//    the larger inflow.
//  - "edge-corrected" (the default): "prandtl-inflow" plus a correction of the disk's own edge
//    vortex. A disk whose load ends at its edge carries a steady vortex there (the pressure jump
//    drives air round the edge; ../shared/papers/000_9c1a5f47ecbe5e62.txt, Discussion), which a
//    rotor does not have: its tip vortices are shed at discrete azimuths and convect away. The
//    vortex makes the disk's annulus-mean inflow fall far below the momentum value of the local
//    load over the outer ~15 % of the radius, with an upwash at the edge. On a uniformly loaded
//    hover disk, where momentum theory gives a uniform annulus-mean inflow, the LBM's inflow
//    relative to its interior value follows
//        E(d) = 1 / (1 + exp(-(d - d_half) / d_width)),   d = (r_tip - r) / R,
//    at 12, 16 and 24 cells per radius alike (d_half 0.095, d_width 0.027; it is a property of
//    the disk's flow, not of the lattice: docs/tip-treatment.md). The section then sees
//        v_blade = v_CFD + (1 - E) v_own + (1/F - 1) v_own,
//    i.e. the edge deficit is replaced by the momentum inflow of the blade's own load, and the
//    inflow inboard of the edge zone (E = 1) is the CFD's.

#include <string_view>

namespace rotorcouple::airloads {

enum class DiskTipModel { lift_factor, prandtl_inflow, edge_corrected };

struct DiskTipTreatment {
  DiskTipModel model = DiskTipModel::edge_corrected;
  // prandtl_inflow, edge_corrected: also Prandtl's root factor at the loaded annulus' inner edge
  // (the root cutout sheds a root vortex as the tip sheds a tip vortex).
  bool root_loss = true;
  // edge_corrected: the disk's edge response E(d) above, d in units of R from the tip.
  double edge_half_width_R = 0.095;
  double edge_transition_R = 0.027;

  bool corrects_inflow() const noexcept { return model != DiskTipModel::lift_factor; }
  // E at r_R on a disk whose loaded annulus ends at tip_r_R (1 without the edge correction).
  double edge_response(double r_R, double tip_r_R) const noexcept;

  // "lift-factor", "prandtl-inflow" or "edge-corrected"; AirloadsInputError (location "model")
  // otherwise.
  static DiskTipModel model_from_name(std::string_view name);
};
std::string_view to_string(DiskTipModel model) noexcept;

// Annulus-mean induced velocity v [m/s] (+ along -n, i.e. down through a thrusting disk) that a
// disk load p [Pa] (+ thrust) induces by the momentum balance of its annulus,
//   p = 2 rho v sqrt(V_t^2 + (V_n + v)^2)
// (Glauert's momentum theory; Leishman 2006 eq. 2.125), V_t the free stream in the disk plane,
// V_n its component along -n (+ climb). Hover: v = sign(p) sqrt(|p| / (2 rho)). The root with the
// sign of p is returned (a negative load induces an upwash); in descent (V_n < 0) the same
// formula is used, which momentum theory does not justify inside the vortex-ring state.
double momentum_induced_velocity(double load_Pa, double density_kg_m3, double in_plane_wind_m_s,
                                 double climb_wind_m_s) noexcept;

}  // namespace rotorcouple::airloads
