#include "coupler/rotor_trim.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "airloads/rotor_disk.hpp"
#include "coupler/comprehensive_setup.hpp"
#include "trim/control_mixing.hpp"
#include "trim/trim_problem.hpp"
#include "trim/trim_solver.hpp"

namespace rotorcouple::coupler {
namespace {

trim::TargetKind target_kind(TrimQuantity q) {
  switch (q) {
    case TrimQuantity::thrust_coefficient:
      return trim::TargetKind::thrust_coefficient;
    case TrimQuantity::thrust:
      return trim::TargetKind::thrust;
    case TrimQuantity::flap_cos:
      return trim::TargetKind::flap_cos;
    case TrimQuantity::flap_sin:
      return trim::TargetKind::flap_sin;
    case TrimQuantity::hub_roll_moment:
      return trim::TargetKind::hub_roll_moment;
    case TrimQuantity::hub_pitch_moment:
      return trim::TargetKind::hub_pitch_moment;
    case TrimQuantity::vehicle_force_x:
      return trim::TargetKind::force_x;
    case TrimQuantity::vehicle_force_y:
      return trim::TargetKind::force_y;
    case TrimQuantity::vehicle_force_z:
      return trim::TargetKind::force_z;
    case TrimQuantity::vehicle_moment_x:
      return trim::TargetKind::moment_x;
    case TrimQuantity::vehicle_moment_y:
      return trim::TargetKind::moment_y;
    case TrimQuantity::vehicle_moment_z:
      return trim::TargetKind::moment_z;
  }
  return trim::TargetKind::other;
}

trim::UnknownKind unknown_kind(TrimControl c) {
  switch (c) {
    case TrimControl::collective:
      return trim::UnknownKind::collective;
    case TrimControl::cyclic_cos:
      return trim::UnknownKind::cyclic_cos;
    case TrimControl::cyclic_sin:
      return trim::UnknownKind::cyclic_sin;
    case TrimControl::shaft_angle:
      return trim::UnknownKind::shaft_pitch;
    case TrimControl::fuselage_pitch:
      return trim::UnknownKind::fuselage_pitch;
    case TrimControl::fuselage_roll:
      return trim::UnknownKind::fuselage_roll;
    case TrimControl::pilot_longitudinal:
      return trim::UnknownKind::pilot_longitudinal;
    case TrimControl::pilot_lateral:
      return trim::UnknownKind::pilot_lateral;
    case TrimControl::pilot_collective:
      return trim::UnknownKind::pilot_collective;
    case TrimControl::pedal:
      return trim::UnknownKind::pedal;
  }
  return trim::UnknownKind::other;
}

// Column of a pilot control in MixingRow::gains (longitudinal, lateral, collective, pedal).
std::optional<std::size_t> pilot_column(TrimControl c) {
  switch (c) {
    case TrimControl::pilot_longitudinal:
      return 0;
    case TrimControl::pilot_lateral:
      return 1;
    case TrimControl::pilot_collective:
      return 2;
    case TrimControl::pedal:
      return 3;
    default:
      return std::nullopt;
  }
}

double& control_of(comprehensive::Controls& c, TrimControl which) {
  return which == TrimControl::collective   ? c.collective_rad
         : which == TrimControl::cyclic_cos ? c.cyclic_cos_rad
                                            : c.cyclic_sin_rad;
}

// The mixing of the case as the trim module's ControlMixing: inputs the four pilot controls,
// outputs "<rotor>/<control>", matrix the gains, offset the offsets.
std::optional<trim::ControlMixing> control_mixing(const Case& c) {
  const std::vector<MixingRow>& rows = c.trim->mixing;
  if (rows.empty()) return std::nullopt;
  std::vector<std::string> outputs;
  Eigen::MatrixXd matrix(static_cast<Eigen::Index>(rows.size()), 4);
  Eigen::VectorXd offset(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto row = static_cast<Eigen::Index>(k);
    outputs.push_back(c.rotors[rows[k].rotor].geometry.name + "/" +
                      std::string(to_string(rows[k].control)));
    for (Eigen::Index j = 0; j < 4; ++j)
      matrix(row, j) = rows[k].gains[static_cast<std::size_t>(j)];
    offset(row) = rows[k].offset_rad;
  }
  return trim::ControlMixing({"longitudinal", "lateral", "collective", "pedal"}, std::move(outputs),
                             std::move(matrix), std::move(offset));
}

// The state one trial point sets.
struct TrimPoint {
  std::vector<comprehensive::Controls> controls;
  double disk_angle_rad = 0.0;
  VehicleAttitude attitude;
};

// The inputs and outcome of one evaluation of every rotor: where each periodic march started and
// how many revolutions it took, so that finite differences about this point can repeat them.
struct EvaluationRecord {
  Eigen::VectorXd x;
  std::vector<std::optional<comprehensive::RotorState>> start;
  std::vector<int> revolutions;
  std::vector<comprehensive::RotorState> end;
};

class RotorTrimProblem final : public trim::TrimProblem {
 public:
  RotorTrimProblem(trim::TrimDefinition definition, const Case& c,
                   const std::vector<comprehensive::RotorModel>& models,
                   const RotorTrimInput& input)
      : trim::TrimProblem(std::move(definition)),
        case_(c),
        models_(models),
        input_(input),
        mixing_(control_mixing(c)) {
    warm_states_.resize(models.size());
  }

  TrimPoint point(const Eigen::VectorXd& x) const {
    TrimPoint p;
    for (const RotorDefinition& r : case_.rotors)
      p.controls.push_back(rotor_controls(r));
    p.disk_angle_rad = case_.flight.disk_angle_rad;
    Eigen::VectorXd pilot = Eigen::VectorXd::Zero(4);
    const auto& unknowns = case_.trim->unknowns;
    for (std::size_t k = 0; k < unknowns.size(); ++k) {
      const TrimUnknown& u = unknowns[k];
      const double v = x[static_cast<Eigen::Index>(k)];
      if (const auto column = pilot_column(u.control)) {
        pilot(static_cast<Eigen::Index>(*column)) = v;
        continue;
      }
      switch (u.control) {
        case TrimControl::collective:
        case TrimControl::cyclic_cos:
        case TrimControl::cyclic_sin:
          control_of(p.controls[*u.rotor], u.control) = v;
          break;
        case TrimControl::shaft_angle:
          p.disk_angle_rad = v;
          break;
        case TrimControl::fuselage_pitch:
          p.attitude.pitch_rad = v;
          break;
        case TrimControl::fuselage_roll:
          p.attitude.roll_rad = v;
          break;
        default:
          break;
      }
    }
    if (mixing_) {
      const Eigen::VectorXd mixed = mixing_->apply(pilot);
      const std::vector<MixingRow>& rows = case_.trim->mixing;
      for (std::size_t k = 0; k < rows.size(); ++k)
        control_of(p.controls[rows[k].rotor], rows[k].control) =
            mixed(static_cast<Eigen::Index>(k));
    }
    return p;
  }

  // Every rotor at point p, each march started from `start` (warm or cold) and run to the
  // periodic tolerance, or for exactly `revolutions` revolutions when given.
  std::vector<comprehensive::RotorSolution> solve_rotors(
      const TrimPoint& p, const std::vector<std::optional<comprehensive::RotorState>>& start,
      const std::vector<int>* revolutions, bool with_maps) const {
    std::vector<comprehensive::RotorSolution> out;
    for (std::size_t i = 0; i < models_.size(); ++i) {
      comprehensive::FlightCondition flight = rotor_flight_condition(case_, i);
      // The shaft angle unknown replaces the flight disk angle; fuselage pitch (nose-up) lowers
      // every rotor's disk angle of attack (+ nose-down) by the same angle.
      flight.disk_angle_of_attack_rad +=
          p.disk_angle_rad - case_.flight.disk_angle_rad - p.attitude.pitch_rad;
      comprehensive::SolveOptions options;
      if (i < input_.delta_airloads.size()) options.delta_airloads = input_.delta_airloads[i];
      if (start[i]) options.initial_state = &*start[i];
      if (revolutions != nullptr) options.fixed_revolutions = (*revolutions)[i];
      // Finite differences repeat these marches (evaluate_rotors): two revolutions at least,
      // so that the repeat's second start is the quasi-Newton step to the perturbed periodic
      // state (comprehensive::SolveOptions::min_revolutions).
      options.min_revolutions = 2;
      if (with_maps)
        options.output_grid =
            i < input_.output_grids.size() ? input_.output_grids[i] : input_.output_grid;
      out.push_back(models_[i].solve(p.controls[i], flight, options));
    }
    return out;
  }

  // The rotors at x as the trim evaluated them (same start, same revolutions: identical
  // results), with maps; a fresh warm-started solve if x was never evaluated.
  std::vector<comprehensive::RotorSolution> final_rotors(const Eigen::VectorXd& x) const {
    if (const EvaluationRecord* r = record_of(x))
      return solve_rotors(point(x), r->start, &r->revolutions, true);
    return solve_rotors(point(x), warm_states_, nullptr, true);
  }

 protected:
  trim::ModelOutput compute(const Eigen::VectorXd& x) override {
    const TrimPoint p = point(x);
    std::vector<comprehensive::RotorSolution> s;
    try {
      s = evaluate_rotors(x, p);
    } catch (const comprehensive::ComprehensiveSolveError&) {
      // No periodic response (stall, divergence): an unusable point, which the solvers back off
      // from (trim_problem.hpp); bad input (an InputError) is not caught and ends the trim.
      trim::ModelOutput failed;
      failed.achieved =
          Eigen::VectorXd::Constant(target_count(), std::numeric_limits<double>::quiet_NaN());
      return failed;
    }
    return output(p, s);
  }

  std::vector<comprehensive::RotorSolution> evaluate_rotors(const Eigen::VectorXd& x,
                                                            const TrimPoint& p) {
    std::vector<comprehensive::RotorSolution> s;
    if (perturbing_ && base_ != nullptr) {
      // Finite-difference point: repeat the base point's marches (start and revolutions), so the
      // difference to the base is smooth in the step; the warm start stays the base's.
      s = solve_rotors(p, base_->start, &base_->revolutions, false);
    } else {
      s = solve_rotors(p, warm_states_, nullptr, false);
      EvaluationRecord r;
      r.x = x;
      r.start = warm_states_;
      for (comprehensive::RotorSolution& rotor : s) {
        r.revolutions.push_back(rotor.revolutions);
        r.end.push_back(rotor.periodic_state);
      }
      // Warm start from the last periodic state: every trim evaluation is a small change of
      // the previous one, so the march settles in a few revolutions instead of many.
      for (std::size_t i = 0; i < s.size(); ++i)
        warm_states_[i] = r.end[i];
      records_.push_back(std::move(r));
      if (records_.size() > max_records) records_.pop_front();
    }
    return s;
  }

  void on_begin_perturbations(const Eigen::VectorXd& base) override {
    perturbing_ = true;
    base_ = record_of(base);  // null if base was never evaluated normally: plain warm starts
  }
  void on_end_perturbations() override {
    perturbing_ = false;
    base_ = nullptr;
  }

 private:
  // Records kept: enough for the points an optimiser may come back to between finite differences
  // (Ipopt asks for the derivatives at its current iterate, evaluated a few points earlier).
  static constexpr std::size_t max_records = 16;

  const EvaluationRecord* record_of(const Eigen::VectorXd& x) const {
    for (auto it = records_.rbegin(); it != records_.rend(); ++it)
      if (it->x.size() == x.size() && it->x == x) return &*it;
    return nullptr;
  }

  trim::ModelOutput output(const TrimPoint& p,
                           const std::vector<comprehensive::RotorSolution>& s) const {
    trim::ModelOutput out;
    const auto& targets = case_.trim->targets;
    out.achieved.resize(static_cast<Eigen::Index>(targets.size()));
    std::optional<VehicleBalance> vehicle;
    if (case_.trim->vehicle) vehicle = vehicle_balance(case_, s, p.attitude, p.disk_angle_rad);
    for (std::size_t k = 0; k < targets.size(); ++k) {
      const TrimTarget& t = targets[k];
      out.achieved[static_cast<Eigen::Index>(k)] =
          t.rotor ? rotor_quantity(t, s[*t.rotor]) : vehicle_quantity(t, *vehicle);
    }
    double power_W = 0.0;
    for (const comprehensive::RotorSolution& r : s)
      power_W += r.power_W;
    out.objective = vehicle ? vehicle->total_power_W : power_W;
    return out;
  }

  static double rotor_quantity(const TrimTarget& t, const comprehensive::RotorSolution& s) {
    switch (t.quantity) {
      case TrimQuantity::thrust_coefficient:
        return s.CT;
      case TrimQuantity::thrust:
        return s.thrust_N;
      case TrimQuantity::flap_cos:
        return s.flap_rad.cos1();
      case TrimQuantity::flap_sin:
        return s.flap_rad.sin1();
      case TrimQuantity::hub_roll_moment:
        return s.hub_moment_Nm.x();
      case TrimQuantity::hub_pitch_moment:
        return s.hub_moment_Nm.y();
      default:
        return std::numeric_limits<double>::quiet_NaN();
    }
  }

  static double vehicle_quantity(const TrimTarget& t, const VehicleBalance& v) {
    switch (t.quantity) {
      case TrimQuantity::vehicle_force_x:
        return v.force_N.x();
      case TrimQuantity::vehicle_force_y:
        return v.force_N.y();
      case TrimQuantity::vehicle_force_z:
        return v.force_N.z();
      case TrimQuantity::vehicle_moment_x:
        return v.moment_Nm.x();
      case TrimQuantity::vehicle_moment_y:
        return v.moment_Nm.y();
      case TrimQuantity::vehicle_moment_z:
        return v.moment_Nm.z();
      default:
        return std::numeric_limits<double>::quiet_NaN();
    }
  }

  const Case& case_;
  const std::vector<comprehensive::RotorModel>& models_;
  const RotorTrimInput& input_;
  std::optional<trim::ControlMixing> mixing_;
  std::vector<std::optional<comprehensive::RotorState>> warm_states_;
  std::deque<EvaluationRecord> records_;
  bool perturbing_ = false;
  const EvaluationRecord* base_ = nullptr;
};

trim::TrimDefinition trim_definition(const Case& c, const std::optional<Eigen::VectorXd>& start) {
  const TrimSettings& t = *c.trim;
  if (start && start->size() != static_cast<Eigen::Index>(t.unknowns.size()))
    throw std::invalid_argument("solve_rotor_trim: " + std::to_string(start->size()) +
                                " initial unknowns for the case's " +
                                std::to_string(t.unknowns.size()) + " trim unknowns");
  trim::TrimDefinition d;
  for (std::size_t k = 0; k < t.unknowns.size(); ++k) {
    const TrimUnknown& u = t.unknowns[k];
    trim::TrimUnknown tu;
    tu.kind = unknown_kind(u.control);
    if (u.rotor) tu.rotor = c.rotors[*u.rotor].geometry.name;
    tu.initial = start ? std::clamp((*start)(static_cast<Eigen::Index>(k)), u.min_rad, u.max_rad)
                       : u.initial_rad;
    tu.lower = u.min_rad;
    tu.upper = u.max_rad;
    if (t.jacobian_step_rad > 0.0) tu.step = t.jacobian_step_rad;
    if (t.max_step_rad > 0.0) tu.max_change = t.max_step_rad;
    d.unknowns.push_back(tu);
  }
  for (const TrimTarget& target : t.targets) {
    // Scaled by the case's tolerance, so "converged" (max |scaled residual| <= 1) means every
    // target is met to the tolerance the case asks for.
    if (target.rotor)
      d.targets.push_back(trim::rotor_target(target_kind(target.quantity),
                                             c.rotors[*target.rotor].geometry.name, target.value,
                                             target.tolerance));
    else
      d.targets.push_back(
          trim::vehicle_target(target_kind(target.quantity), target.value, target.tolerance));
  }
  if (t.objective == TrimObjective::minimum_power) {
    // rho A (Omega R)^3 of the first rotor (the power of C_P = 1) times 1e-4: a scaled objective
    // of order one for C_P ~ 1e-4.
    const RotorDefinition& r = c.rotors.front();
    const double reference_W = c.atmosphere.state.density_kg_m3 * r.geometry.disk_area_m2() *
                               std::pow(r.tip_speed_m_s(), 3);
    d.objective = trim::TrimObjective{"power_W", reference_W * 1e-4};
  }
  return d;
}

// Ideal induced velocity of an edgewise rotor of disk area A at thrust T in a free stream V in
// its plane (Glauert: v = T/(2 rho A sqrt(V^2 + v^2))), solved in closed form for v^2:
// v^4 + V^2 v^2 - (T/(2 rho A))^2 = 0 (Johnson, Helicopter Theory 1980, §4.1.1).
double edgewise_induced_velocity_m_s(double thrust_N, double density_kg_m3, double area_m2,
                                     double speed_m_s) {
  const double c = std::fabs(thrust_N) / (2.0 * density_kg_m3 * area_m2);
  const double V2 = speed_m_s * speed_m_s;
  return std::sqrt(0.5 * (std::sqrt(V2 * V2 + 4.0 * c * c) - V2));
}

}  // namespace

VehicleBalance vehicle_balance(const Case& c,
                               const std::vector<comprehensive::RotorSolution>& rotors,
                               const VehicleAttitude& attitude, double disk_angle_rad) {
  const Vehicle& v = *c.trim->vehicle;
  const Eigen::Vector3d& cg = v.center_of_gravity_m;
  VehicleBalance b;
  // Rotor hub loads turned from each hub frame to the case frame (airloads::HubFrame), moments
  // carried from the hub centre to the CG.
  for (std::size_t i = 0; i < rotors.size(); ++i) {
    const airloads::HubFrame hub = airloads::HubFrame::of(c.rotors[i].geometry);
    const Eigen::Vector3d F = hub.axes * rotors[i].hub_force_N;
    const Eigen::Vector3d M = hub.axes * rotors[i].hub_moment_Nm;
    b.rotor_force_N += F;
    b.moment_Nm += M + (hub.origin_m - cg).cross(F);
    b.total_power_W += rotors[i].power_W;
  }
  // Weight: gravity in body axes for pitch theta (nose-up) then roll phi (starboard down), the
  // aerospace Euler sequence with x forward, z down (Etkin & Reid, Dynamics of Flight 1996,
  // eq. 4.4,3: g (-sin theta, sin phi cos theta, cos phi cos theta)) mapped to x aft, z up.
  const double th = attitude.pitch_rad, ph = attitude.roll_rad;
  b.weight_N = v.gross_weight_N * Eigen::Vector3d(std::sin(th), std::sin(ph) * std::cos(th),
                                                  -std::cos(ph) * std::cos(th));
  // Parasite drag at the CG along the relative wind, whose angle in the body x-z plane is the
  // flight disk angle (the flight-path angle in free flight) less the pitch attitude. The
  // lateral wind that roll adds (-V sin phi sin theta) is second order and neglected, as in the
  // rotor models (docs/trim.md §6.2).
  const double V = c.flight.speed_m_s;
  const double a = disk_angle_rad - th;
  const double q = 0.5 * c.atmosphere.state.density_kg_m3 * V * V;
  b.drag_N = q * v.flat_plate_area_m2 * Eigen::Vector3d(std::cos(a), 0.0, -std::sin(a));
  b.force_N = b.rotor_force_N + b.weight_N + b.drag_N;
  // Tail rotor: the side force along +y at its position that zeroes the yaw moment about the CG,
  // (r x F)_z = r_x T = -N; it adds Y = T and a rolling moment -r_z T.
  if (v.tail_rotor) {
    const Eigen::Vector3d r = v.tail_rotor->position_m - cg;
    const double T = -b.moment_Nm.z() / r.x();
    b.tail_rotor_thrust_N = T;
    b.force_N.y() += T;
    b.moment_Nm += r.cross(Eigen::Vector3d(0.0, T, 0.0));
    if (v.tail_rotor->radius_m > 0.0) {
      const double area = std::numbers::pi * v.tail_rotor->radius_m * v.tail_rotor->radius_m;
      b.tail_rotor_power_W =
          v.tail_rotor->induced_power_factor * std::fabs(T) *
          edgewise_induced_velocity_m_s(T, c.atmosphere.state.density_kg_m3, area, V);
    }
    b.total_power_W += b.tail_rotor_power_W;
  }
  return b;
}

RotorTrimOutcome solve_rotor_trim(const Case& c,
                                  const std::vector<comprehensive::RotorModel>& models,
                                  const RotorTrimInput& input) {
  RotorTrimProblem problem(trim_definition(c, input.initial_unknowns), c, models, input);
  trim::TrimOptions options;
  options.tolerance = 1.0;  // residuals are scaled by the case tolerances
  options.max_iterations = c.trim->max_iterations;
  options.goal = c.trim->objective == TrimObjective::minimum_power ? trim::TrimGoal::minimum_power
                                                                   : trim::TrimGoal::residual;
  // Minimum power: central differences, so that the power gradient has no O(h) bias
  // (docs/trim.md §3.2).
  if (options.goal == trim::TrimGoal::minimum_power)
    options.difference = trim::FiniteDifference::central;
  options.initial_jacobian = input.initial_jacobian;
  const auto solver = trim::make_trim_solver(to_string(c.trim->solver));

  RotorTrimOutcome outcome;
  outcome.result = solver->solve(problem, options);
  const TrimPoint p = problem.point(outcome.result.x);
  outcome.rotors = problem.final_rotors(outcome.result.x);
  outcome.controls = p.controls;
  outcome.disk_angle_rad = p.disk_angle_rad;
  outcome.attitude = p.attitude;
  if (c.trim->vehicle)
    outcome.vehicle = vehicle_balance(c, outcome.rotors, p.attitude, p.disk_angle_rad);
  return outcome;
}

}  // namespace rotorcouple::coupler
