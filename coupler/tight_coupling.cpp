#include "coupler/tight_coupling.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>

#include "airloads/input_error.hpp"
#include "airloads/text_file.hpp"
#include "coupler/cfd_setup.hpp"
#include "coupler/comprehensive_setup.hpp"
#include "coupler/coupled_run.hpp"
#include "coupler/restart_state.hpp"
#include "coupler/rotor_trim.hpp"
#include "solvers/comprehensive/rotor_march.hpp"
#include "solvers/lbm/actuator_disk_flow.hpp"
#include "solvers/lbm/filtered_lifting_line.hpp"
#include "trim/butterworth_filter.hpp"

namespace rotorcouple::coupler {
namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;
constexpr double tight_deg_per_rad = 180.0 / std::numbers::pi;

std::string number(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.9g", v);
  return buffer;
}

// One rotor of the march: the comprehensive march, where its hub sits in the lattice, the
// filtered lifting-line state of its blades and the sums of the revolution in progress.
struct MarchedRotor {
  std::string name;
  std::optional<comprehensive::RotorMarch> march;
  airloads::HubFrame frame;
  double omega_rad_s = 0.0;
  double force_unit_N = 0.0;    // rho A (Omega R)^2
  double moment_unit_Nm = 0.0;  // ... x R
  // Filtered lifting-line correction (lbm/filtered_lifting_line.hpp): element centres and
  // boundaries along the span, optimal cores; per blade the circulation of the last exchange,
  // the relaxed correction (m/s) and the lift direction (blade frame).
  std::vector<double> station_m, boundary_m, optimal_width_m;
  std::vector<std::vector<double>> circulation_m2_s, correction_m_s;
  std::vector<std::vector<Eigen::Vector3d>> lift_axis;
  // The revolution in progress, weighted by the lattice steps each exchange holds.
  double weight = 0.0, thrust_sum = 0.0, torque_sum = 0.0;
  double flap_sum = 0.0, flap_cos_sum = 0.0, flap_sin_sum = 0.0;
  // Per element, all blades: thrust per span, cl on the relative wind, and c_n on the local
  // rotational dynamic pressure 1/2 rho (Omega r)^2 c (NASA TM-81232 Table 17's "cl").
  std::vector<double> thrust_per_m_sum, cl_sum, cn_sum;
  // Completed revolutions: the means, and the sectional means.
  std::vector<TightRotorRevolution> revolutions;
  std::vector<std::vector<double>> thrust_per_m, cl, cn;

  std::size_t elements() const { return station_m.size(); }
  int blades() const { return march->blade_count(); }

  // Blade-frame vector -> case frame at blade azimuth psi.
  Eigen::Vector3d to_case(const Eigen::Vector3d& v, double psi) const {
    return v.x() * frame.radial_axis(psi) + v.y() * frame.tangential_axis(psi) +
           v.z() * frame.thrust_axis();
  }
  Eigen::Vector3d to_blade(const Eigen::Vector3d& v, double psi) const {
    return {v.dot(frame.radial_axis(psi)), v.dot(frame.tangential_axis(psi)),
            v.dot(frame.thrust_axis())};
  }
};

// The case's rotor models, with the comprehensive tip loss off where the lines take none
// (/cfd/lbm/actuator_line/tip_loss false).
std::vector<comprehensive::RotorModel> march_models(const Case& c) {
  std::vector<comprehensive::RotorModel> models;
  for (std::size_t i = 0; i < c.rotors.size(); ++i) {
    comprehensive::RotorModelInput input = rotor_model_input(c, i);
    if (!c.cfd.lbm->line.tip_loss) input.tip_loss = airloads::TipLoss();
    models.emplace_back(input, comprehensive_settings(c));
  }
  return models;
}

// The trim while time-marching: the case's rotor targets, filtered, and a Newton step on the
// rotor controls with the comprehensive trim's Jacobian (d scaled residual / d unknown).
struct MarchTrim {
  std::vector<TrimTarget> targets;
  std::vector<TrimUnknown> unknowns;
  Eigen::MatrixXd jacobian;
  Eigen::VectorXd x;  // the unknowns now (rad)
  std::optional<trim::ResidualFilter> filter;
  Eigen::VectorXd filtered, scaled_residual;
  int revolutions_since_update = 0;
  int updates = 0;
  bool in_tolerance = false;
};

// The elements of every blade of `r` turned on by dpsi from where the march has them (the held
// steps between exchanges turn the blades rigidly with the shaft), appended to `out`.
void append_elements(const MarchedRotor& r, double dpsi, std::vector<lbm::LineElement>& out) {
  for (const comprehensive::MarchBlade& b : r.march->blades()) {
    const double psi = b.azimuth_rad + dpsi;
    for (const comprehensive::MarchElement& e : b.elements) {
      const comprehensive::SectionMotion& m = e.motion;
      // The chord from the leading edge to the trailing edge: the forward axis turned up by the
      // pitch, reversed.
      const Eigen::Vector3d leading =
          std::cos(e.pitch_rad) * m.forward + std::sin(e.pitch_rad) * m.normal;
      lbm::LineElement le;
      le.position_m = r.frame.origin_m + r.to_case(m.position_m, psi);
      le.span_axis = r.to_case(m.span, psi).normalized();
      le.chord_axis = r.to_case(-leading, psi).normalized();
      le.thickness_axis = le.span_axis.cross(le.chord_axis);
      le.span_width_m = e.width_m;
      le.chord_m = e.chord_m;
      out.push_back(le);
    }
  }
}

// The loads of the last evaluate() as forces of the air on each element [N, case frame], scaled
// by `ramp`, turned on by dpsi.
void append_forces(const MarchedRotor& r, double dpsi, double ramp,
                   std::vector<Eigen::Vector3d>& out) {
  for (const comprehensive::MarchBlade& b : r.march->blades())
    for (const comprehensive::MarchElement& e : b.elements)
      out.push_back(ramp * e.width_m * r.to_case(e.load.force_N_per_m, b.azimuth_rad + dpsi));
}

TightRotorRevolution mean_of(const std::vector<TightRotorRevolution>& revs, std::size_t first,
                             std::size_t count) {
  TightRotorRevolution m;
  const double w = 1.0 / static_cast<double>(count);
  for (std::size_t q = first; q < first + count; ++q) {
    const TightRotorRevolution& r = revs[q];
    m.thrust_N += w * r.thrust_N;
    m.torque_Nm += w * r.torque_Nm;
    m.power_W += w * r.power_W;
    m.CT += w * r.CT;
    m.CQ += w * r.CQ;
    m.flap_mean_deg += w * r.flap_mean_deg;
    m.flap_cos_deg += w * r.flap_cos_deg;
    m.flap_sin_deg += w * r.flap_sin_deg;
  }
  return m;
}

// The least-squares trend of values[first, first + count) per revolution, times count: how far
// a straight line through them moves over the window.
double trend_over(const std::vector<TightRotorRevolution>& revs, std::size_t first,
                  std::size_t count, double TightRotorRevolution::*quantity) {
  const double n = static_cast<double>(count);
  const double x_mean = 0.5 * (n - 1.0);
  double y_mean = 0.0;
  for (std::size_t q = 0; q < count; ++q)
    y_mean += revs[first + q].*quantity / n;
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t q = 0; q < count; ++q) {
    const double x = static_cast<double>(q) - x_mean;
    sxy += x * (revs[first + q].*quantity - y_mean);
    sxx += x * x;
  }
  return sxx > 0.0 ? std::abs(sxy / sxx) * n : 0.0;
}

std::vector<double> sectional_mean(const std::vector<std::vector<double>>& revs, std::size_t first,
                                   std::size_t count) {
  std::vector<double> m(revs[first].size(), 0.0);
  for (std::size_t q = first; q < first + count; ++q)
    for (std::size_t e = 0; e < m.size(); ++e)
      m[e] += revs[q][e] / static_cast<double>(count);
  return m;
}

// ---- restart file helpers -------------------------------------------------------------------
// Doubles go into JSON at round-trip precision (nlohmann writes 17 significant digits), so a
// restored state is bit-identical; the non-finite values a measure can take are null.

nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}
double number_or(const nlohmann::json& j, double fallback) {
  return j.is_null() ? fallback : j.get<double>();
}

nlohmann::json revolution_json(const TightRotorRevolution& m) {
  return {m.thrust_N,
          m.torque_Nm,
          m.power_W,
          m.CT,
          m.CQ,
          m.flap_mean_deg,
          m.flap_cos_deg,
          m.flap_sin_deg,
          m.collective_deg,
          m.cyclic_cos_deg,
          m.cyclic_sin_deg};
}
TightRotorRevolution revolution_of(const nlohmann::json& j) {
  TightRotorRevolution m;
  double* fields[] = {&m.thrust_N,
                      &m.torque_Nm,
                      &m.power_W,
                      &m.CT,
                      &m.CQ,
                      &m.flap_mean_deg,
                      &m.flap_cos_deg,
                      &m.flap_sin_deg,
                      &m.collective_deg,
                      &m.cyclic_cos_deg,
                      &m.cyclic_sin_deg};
  for (std::size_t i = 0; i < std::size(fields); ++i)
    *fields[i] = j.at(i).get<double>();
  return m;
}

nlohmann::json vectors_json(const std::vector<std::vector<Eigen::Vector3d>>& v) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& row : v) {
    nlohmann::json r = nlohmann::json::array();
    for (const Eigen::Vector3d& x : row)
      r.push_back({x.x(), x.y(), x.z()});
    out.push_back(r);
  }
  return out;
}
std::vector<std::vector<Eigen::Vector3d>> vectors_of(const nlohmann::json& j) {
  std::vector<std::vector<Eigen::Vector3d>> out;
  for (const auto& row : j) {
    auto& r = out.emplace_back();
    for (const auto& x : row)
      r.emplace_back(x.at(0).get<double>(), x.at(1).get<double>(), x.at(2).get<double>());
  }
  return out;
}

nlohmann::json state_json(const comprehensive::RotorState& s) {
  return {{"coordinates", s.coordinates},
          {"coordinate_rates", s.coordinate_rates},
          {"inflow_states", s.inflow_states}};
}
comprehensive::RotorState state_of(const nlohmann::json& j) {
  comprehensive::RotorState s;
  s.coordinates = j.at("coordinates").get<std::vector<double>>();
  s.coordinate_rates = j.at("coordinate_rates").get<std::vector<double>>();
  s.inflow_states = j.at("inflow_states").get<std::vector<double>>();
  return s;
}

constexpr const char* restart_format = "rotorcouple tight coupling restart";
constexpr int restart_version = 1;

class TightRun {
 public:
  TightRun(const Case& c, const TightRunOptions& options, const TightRunObserver& observer)
      : c_(c), options_(options), observer_(observer), settings_(c.coupling.tight) {}

  TightRunResult run() {
    const auto start = std::chrono::steady_clock::now();
    check_case();
    hash_ = case_hash(options_.case_text.empty() ? airloads::read_text_file(c_.file)
                                                 : options_.case_text);
    if (options_.resume) {
      resume();
    } else {
      std::filesystem::remove_all(restart_path());
      build_rotors();
      build_flow();
    }
    march();
    result_.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    result_.seconds_per_revolution = steps_this_run_ > 0
                                         ? result_.wall_time_s *
                                               static_cast<double>(result_.steps_per_revolution) /
                                               static_cast<double>(steps_this_run_)
                                         : 0.0;
    write_outputs(true);
    return result_;
  }

 private:
  void check_case() const {
    if (c_.coupling.mode != CouplingMode::tight)
      throw CaseError(c_.file.string(), "/coupling/mode", std::string(to_string(c_.coupling.mode)),
                      "\"tight\" for a tight coupling run");
    // The loader refuses these already; a Case built or changed in code is checked again.
    if (c_.trim && !c_.trim->targets.empty()) {
      if (const std::optional<CaseProblem> p = tight_trim_problem(*c_.trim))
        throw CaseError(c_.file.string(), p->location, p->value, p->expected);
    }
    if (options_.output_dir.empty())
      throw CaseError(c_.file.string(), "/output/dir", "\"\"", "an output directory for the run");
  }

  // Each rotor's starting point: its periodic response with the comprehensive inflow model, at
  // the case's controls or trimmed by the comprehensive model to the case's targets.
  void build_rotors() {
    models_ = march_models(c_);
    std::vector<comprehensive::RotorSolution> starts;
    std::vector<comprehensive::Controls> controls;
    if (c_.trim && !c_.trim->targets.empty()) {
      RotorTrimOutcome o = solve_rotor_trim(c_, models_);
      if (!o.result.converged || !o.result.jacobian)
        throw std::runtime_error(
            "the comprehensive trim that starts the tight march did not "
            "converge: " +
            o.result.reason);
      MarchTrim t;
      t.targets = c_.trim->targets;
      t.unknowns = c_.trim->unknowns;
      t.jacobian = *o.result.jacobian;
      t.x = o.result.x;
      result_.start_trim = trim_summary_json(o.result);
      trim_ = std::move(t);
      starts = std::move(o.rotors);
      controls = std::move(o.controls);
    } else {
      for (std::size_t i = 0; i < c_.rotors.size(); ++i) {
        starts.push_back(
            models_[i].solve(rotor_controls(c_.rotors[i]), rotor_flight_condition(c_, i)));
        controls.push_back(starts.back().controls);
      }
    }
    for (std::size_t i = 0; i < c_.rotors.size(); ++i) {
      start_thrust_N_.push_back(starts[i].thrust_N);
      start_states_.push_back(starts[i].periodic_state);
      rotors_.push_back(make_rotor(i, controls[i], start_states_.back()));
    }
  }

  // Rotor i's march from `start` (a periodic state of its model) at `controls`, with zero
  // lifting-line correction and no revolutions yet.
  MarchedRotor make_rotor(std::size_t i, const comprehensive::Controls& controls,
                          const comprehensive::RotorState& start) const {
    const double rho = c_.atmosphere.state.density_kg_m3;
    const RotorDefinition& def = c_.rotors[i];
    MarchedRotor r;
    r.name = def.geometry.name;
    r.march.emplace(models_[i], controls, rotor_flight_condition(c_, i), start,
                    def.geometry.azimuth_phase_rad);
    r.frame = airloads::HubFrame::of(def.geometry);
    r.omega_rad_s = def.omega_rad_s;
    const double tip = def.tip_speed_m_s();
    r.force_unit_N = rho * def.geometry.disk_area_m2() * tip * tip;
    r.moment_unit_Nm = r.force_unit_N * def.geometry.radius_m;
    const auto& first = r.march->blades().front().elements;
    r.boundary_m.push_back(first.front().r_R * def.geometry.radius_m - 0.5 * first.front().width_m);
    for (const comprehensive::MarchElement& e : first) {
      r.station_m.push_back(e.r_R * def.geometry.radius_m);
      r.boundary_m.push_back(r.boundary_m.back() + e.width_m);
      r.optimal_width_m.push_back(c_.cfd.lbm->line.optimal_core_chords * e.chord_m);
    }
    const std::size_t n = r.elements(), nb = static_cast<std::size_t>(r.blades());
    r.circulation_m2_s.assign(nb, std::vector<double>(n, 0.0));
    r.correction_m_s.assign(nb, std::vector<double>(n, 0.0));
    r.lift_axis.assign(nb, std::vector<Eigen::Vector3d>(n, Eigen::Vector3d::UnitZ()));
    r.thrust_per_m_sum.assign(n, 0.0);
    r.cl_sum.assign(n, 0.0);
    r.cn_sum.assign(n, 0.0);
    return r;
  }

  void build_flow() {
    const lbm::DiskFlowSettings settings =
        lbm_adapter_settings(c_, lbm::DiskLoadMode::blade_element).flow;
    std::vector<airloads::RotorGeometry> geometries;
    std::vector<double> thrust_estimate_N;
    for (std::size_t i = 0; i < c_.rotors.size(); ++i) {
      geometries.push_back(c_.rotors[i].geometry);
      // The wake speed that sets the lattice velocity scale (units.hpp); a rotor trimmed to
      // little or negative thrust still needs one.
      thrust_estimate_N.push_back(std::max(start_thrust_N_[i], 1e-3 * rotors_[i].force_unit_N));
    }
    flow_ = std::make_unique<lbm::ActuatorDiskFlow>(
        settings, flow_conditions(c_, c_.flight.disk_angle_rad), geometries, thrust_estimate_N);
    std::string text = flow_->units().describe();
    if (!text.empty() && text.back() != '\n') text += '\n';
    text += flow_->describe_boundaries();
    for (const std::string& w : flow_->units().warnings())
      text += "\nwarning: " + w;
    result_.lattice_description = text;
    const lbm::ActuatorLineSettings& ls = flow_->settings().line;
    les_core_m_ =
        flow_->units().dx_m() * (ls.kernel.type == lbm::ProjectionKernelType::anisotropic_gaussian
                                     ? std::sqrt(ls.kernel.chord_width * ls.kernel.thickness_width)
                                     : ls.kernel.width);
  }

  // Step 1 of the scheme for every rotor: the air at the elements, corrected, into each march.
  void exchange(double ramp) {
    elements_.clear();
    for (const MarchedRotor& r : rotors_)
      append_elements(r, 0.0, elements_);
    const std::vector<Eigen::Vector3d> air_case = flow_->sample_line_elements(elements_);
    const lbm::ActuatorLineSettings& ls = flow_->settings().line;
    const double rho = c_.atmosphere.state.density_kg_m3;
    std::size_t p = 0;
    for (MarchedRotor& r : rotors_) {
      if (ls.filtered_lifting_line) {
        for (std::size_t b = 0; b < r.circulation_m2_s.size(); ++b) {
          const std::vector<double> target = lbm::filtered_lifting_line_correction(
              r.station_m, r.boundary_m, r.circulation_m2_s[b], r.optimal_width_m, les_core_m_);
          for (std::size_t e = 0; e < target.size(); ++e)
            r.correction_m_s[b][e] +=
                ls.correction_relaxation * (target[e] - r.correction_m_s[b][e]);
        }
      }
      air_.clear();
      for (std::size_t b = 0; b < r.march->blades().size(); ++b) {
        const double psi = r.march->blades()[b].azimuth_rad;
        for (std::size_t e = 0; e < r.elements(); ++e) {
          Eigen::Vector3d a = r.to_blade(air_case[p++], psi);
          if (ls.filtered_lifting_line) a += r.correction_m_s[b][e] * r.lift_axis[b][e];
          air_.push_back(a);
        }
      }
      r.march->evaluate(air_);
      // The circulation the fluid receives (ramped) and the lift direction, for the next
      // correction: normal to the relative wind in the section plane.
      for (std::size_t b = 0; b < r.march->blades().size(); ++b) {
        const comprehensive::MarchBlade& blade = r.march->blades()[b];
        for (std::size_t e = 0; e < r.elements(); ++e) {
          const comprehensive::MarchElement& el = blade.elements[e];
          r.circulation_m2_s[b][e] =
              el.speed_m_s > 0.0 ? ramp * el.lift_N_per_m / (rho * el.speed_m_s) : 0.0;
          const double phi = el.inflow_angle_rad;
          r.lift_axis[b][e] = std::cos(phi) * el.motion.normal - std::sin(phi) * el.motion.forward;
        }
      }
    }
  }

  // The loads of this exchange into the revolution's sums, weighted by the steps they hold.
  void accumulate(double steps) {
    const double rho = c_.atmosphere.state.density_kg_m3;
    for (MarchedRotor& r : rotors_) {
      r.weight += steps;
      r.thrust_sum += steps * r.march->thrust_N();
      r.torque_sum += steps * r.march->torque_Nm();
      const comprehensive::MarchBlade& b1 = r.march->blades().front();
      const double beta = b1.angles.flap_rad;
      r.flap_sum += steps * beta;
      r.flap_cos_sum += steps * beta * std::cos(b1.azimuth_rad);
      r.flap_sin_sum += steps * beta * std::sin(b1.azimuth_rad);
      for (const comprehensive::MarchBlade& b : r.march->blades())
        for (std::size_t e = 0; e < r.elements(); ++e) {
          const comprehensive::MarchElement& el = b.elements[e];
          r.thrust_per_m_sum[e] += steps * el.load.force_N_per_m.z();
          const double q = 0.5 * rho * el.speed_m_s * el.speed_m_s * el.chord_m;
          r.cl_sum[e] += steps * (q > 0.0 ? el.lift_N_per_m / q : 0.0);
          // Normal to the chord, up: the forward axis turned up by the pitch, turned by 90 deg.
          const Eigen::Vector3d chord_normal = std::cos(el.pitch_rad) * el.motion.normal -
                                               std::sin(el.pitch_rad) * el.motion.forward;
          const double speed = r.omega_rad_s * el.motion.position_m.norm();
          const double q_rot = 0.5 * rho * speed * speed * el.chord_m;
          r.cn_sum[e] +=
              steps * (q_rot > 0.0 ? el.load.force_N_per_m.dot(chord_normal) / q_rot : 0.0);
        }
    }
  }

  // A revolution is complete: its means, the periodicity measure.
  double close_revolution(int revolution, double time_s) {
    const auto window = static_cast<std::size_t>(settings_.average_revolutions);
    double change = 0.0;
    TightRevolution rev;
    rev.revolution = revolution;
    rev.time_s = time_s;
    for (MarchedRotor& r : rotors_) {
      TightRotorRevolution m;
      const double w = r.weight;
      m.thrust_N = r.thrust_sum / w;
      m.torque_Nm = r.torque_sum / w;
      m.power_W = m.torque_Nm * r.omega_rad_s;
      m.CT = m.thrust_N / r.force_unit_N;
      m.CQ = m.torque_Nm / r.moment_unit_Nm;
      m.flap_mean_deg = tight_deg_per_rad * r.flap_sum / w;
      m.flap_cos_deg = tight_deg_per_rad * 2.0 * r.flap_cos_sum / w;
      m.flap_sin_deg = tight_deg_per_rad * 2.0 * r.flap_sin_sum / w;
      const comprehensive::Controls& u = r.march->controls();
      m.collective_deg = tight_deg_per_rad * u.collective_rad;
      m.cyclic_cos_deg = tight_deg_per_rad * u.cyclic_cos_rad;
      m.cyclic_sin_deg = tight_deg_per_rad * u.cyclic_sin_rad;
      r.revolutions.push_back(m);
      const double blades = static_cast<double>(r.blades());
      std::vector<double> dT(r.elements()), cl(r.elements()), cn(r.elements());
      for (std::size_t e = 0; e < r.elements(); ++e) {
        dT[e] = r.thrust_per_m_sum[e] / (w * blades);
        cl[e] = r.cl_sum[e] / (w * blades);
        cn[e] = r.cn_sum[e] / (w * blades);
      }
      r.thrust_per_m.push_back(dT);
      r.cl.push_back(cl);
      r.cn.push_back(cn);
      r.weight = r.thrust_sum = r.torque_sum = r.flap_sum = r.flap_cos_sum = r.flap_sin_sum = 0.0;
      std::fill(r.thrust_per_m_sum.begin(), r.thrust_per_m_sum.end(), 0.0);
      std::fill(r.cl_sum.begin(), r.cl_sum.end(), 0.0);
      std::fill(r.cn_sum.begin(), r.cn_sum.end(), 0.0);
      rev.rotors.push_back(m);
      const std::size_t have = r.revolutions.size();
      if (have < first_comparable_ + 2 * window) {
        change = std::numeric_limits<double>::infinity();
        continue;
      }
      const TightRotorRevolution now = mean_of(r.revolutions, have - window, window);
      const TightRotorRevolution before = mean_of(r.revolutions, have - 2 * window, window);
      // The change of the window mean and the trend across both windows (a slow drift, the
      // starting vortex leaving the box, moves both means alike and passes the first alone),
      // relative to the value, or to 1e-4 of the rotor's force (moment) unit near zero.
      const double thrust_scale = std::max(std::abs(now.thrust_N), 1e-4 * r.force_unit_N);
      const double torque_scale = std::max(std::abs(now.torque_Nm), 1e-4 * r.moment_unit_Nm);
      const std::size_t from = have - 2 * window;
      const double thrust_change =
          std::max(std::abs(now.thrust_N - before.thrust_N),
                   trend_over(r.revolutions, from, 2 * window, &TightRotorRevolution::thrust_N)) /
          thrust_scale;
      const double torque_change =
          std::max(std::abs(now.torque_Nm - before.torque_Nm),
                   trend_over(r.revolutions, from, 2 * window, &TightRotorRevolution::torque_Nm)) /
          torque_scale;
      change = std::max({change, thrust_change, torque_change});
    }
    rev.change = change;
    result_.history.push_back(rev);
    return change;
  }

  // The trim targets' quantities now (SI): thrust and CT of the last evaluate(), the
  // multiblade first flap harmonics (2/N_b) sum_b beta_b (cos, sin) psi_b, whose N_b/rev and
  // higher content the filter removes.
  Eigen::VectorXd target_sample() const {
    const MarchTrim& t = *trim_;
    Eigen::VectorXd v(static_cast<Eigen::Index>(t.targets.size()));
    for (std::size_t i = 0; i < t.targets.size(); ++i) {
      const TrimTarget& target = t.targets[i];
      const MarchedRotor& r = rotors_[*target.rotor];
      double value = 0.0;
      switch (target.quantity) {
        case TrimQuantity::thrust_coefficient:
          value = r.march->thrust_N() / r.force_unit_N;
          break;
        case TrimQuantity::thrust:
          value = r.march->thrust_N();
          break;
        case TrimQuantity::flap_cos:
        case TrimQuantity::flap_sin: {
          const bool cosine = target.quantity == TrimQuantity::flap_cos;
          for (const comprehensive::MarchBlade& b : r.march->blades())
            value +=
                b.angles.flap_rad * (cosine ? std::cos(b.azimuth_rad) : std::sin(b.azimuth_rad));
          value *= 2.0 / r.blades();
          break;
        }
        default:
          break;  // check_trim admits no other quantity
      }
      v(static_cast<Eigen::Index>(i)) = value;
    }
    return v;
  }

  // At the end of a revolution: the filtered residual, and a control update every
  // trim_interval_revolutions while it is out of tolerance (not in the ramp's revolution).
  // Returns whether every filtered target holds (true without a trim).
  bool update_trim(bool ramp_revolution) {
    if (!trim_) return true;
    MarchTrim& t = *trim_;
    const auto n = static_cast<Eigen::Index>(t.targets.size());
    t.scaled_residual.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const TrimTarget& target = t.targets[static_cast<std::size_t>(i)];
      t.scaled_residual(i) = (t.filtered(i) - target.value) / target.tolerance;
    }
    t.in_tolerance = t.scaled_residual.cwiseAbs().maxCoeff() <= 1.0;
    if (ramp_revolution) {
      // The loads of the ramp (from the impulsive start in still air) are no trim state: the
      // filter starts again from the first sample after it, the interval counts from here.
      t.filter->reset();
      t.in_tolerance = false;
      return false;
    }
    ++t.revolutions_since_update;
    if (t.in_tolerance || t.revolutions_since_update < settings_.trim_interval_revolutions)
      return t.in_tolerance;
    // Newton: J dx = -r in scaled residuals; the step limited as the case's trim limits it.
    Eigen::VectorXd dx =
        -settings_.trim_relaxation * t.jacobian.colPivHouseholderQr().solve(t.scaled_residual);
    const double largest = dx.cwiseAbs().maxCoeff();
    if (c_.trim->max_step_rad > 0.0 && largest > c_.trim->max_step_rad)
      dx *= c_.trim->max_step_rad / largest;
    for (Eigen::Index j = 0; j < dx.size(); ++j) {
      const TrimUnknown& u = t.unknowns[static_cast<std::size_t>(j)];
      t.x(j) = std::clamp(t.x(j) + dx(j), u.min_rad, u.max_rad);
    }
    for (std::size_t i = 0; i < rotors_.size(); ++i) {
      comprehensive::Controls u = rotors_[i].march->controls();
      for (std::size_t j = 0; j < t.unknowns.size(); ++j) {
        if (t.unknowns[j].rotor != i) continue;
        const double x = t.x(static_cast<Eigen::Index>(j));
        switch (t.unknowns[j].control) {
          case TrimControl::collective:
            u.collective_rad = x;
            break;
          case TrimControl::cyclic_cos:
            u.cyclic_cos_rad = x;
            break;
          case TrimControl::cyclic_sin:
            u.cyclic_sin_rad = x;
            break;
          default:
            break;  // check_trim admits rotor controls only
        }
      }
      rotors_[i].march->set_controls(u);
    }
    t.revolutions_since_update = 0;
    ++t.updates;
    first_comparable_ = rotors_.front().revolutions.size();
    return false;
  }

  std::filesystem::path restart_path() const { return options_.output_dir / "tight" / "restart"; }

  // DIR/tight/restart after a completed revolution: the lattice file and state.json, written
  // into restart.tmp and swapped in by renames, so a failure at any moment leaves the previous
  // revolution's restart (or this one's) whole.
  void save_restart() {
    namespace fs = std::filesystem;
    const fs::path dir = restart_path();
    const fs::path tmp = dir.string() + ".tmp", old = dir.string() + ".old";
    fs::remove_all(tmp);
    fs::create_directories(tmp);
    flow_->save_restart(tmp / "lattice.rclbm");
    nlohmann::json j;
    j["format"] = restart_format;
    j["version"] = restart_version;
    j["case_hash"] = hash_;
    j["case_file"] = c_.file.string();
    j["lattice_time_step"] = flow_->time_step();
    j["steps"] = steps_;
    j["revolution"] = revolution_;
    j["revolution_start"] = revolution_start_;
    j["next_row"] = next_row_;
    j["first_comparable"] = first_comparable_;
    j["fresh"] = fresh_;
    j["finished"] = finished_;
    j["converged"] = result_.converged;
    j["start_thrust_N"] = start_thrust_N_;
    j["rotors"] = nlohmann::json::array();
    for (std::size_t i = 0; i < rotors_.size(); ++i) {
      const MarchedRotor& r = rotors_[i];
      const comprehensive::Controls& u = r.march->controls();
      const comprehensive::RotorState now = r.march->state();
      nlohmann::json revs = nlohmann::json::array();
      for (const TightRotorRevolution& m : r.revolutions)
        revs.push_back(revolution_json(m));
      j["rotors"].push_back(
          {{"start", state_json(start_states_[i])},
           {"coordinates", now.coordinates},
           {"coordinate_rates", now.coordinate_rates},
           {"time_s", r.march->time_s()},
           {"controls_rad", {u.collective_rad, u.cyclic_cos_rad, u.cyclic_sin_rad}},
           {"circulation_m2_s", r.circulation_m2_s},
           {"correction_m_s", r.correction_m_s},
           {"lift_axis", vectors_json(r.lift_axis)},
           {"revolutions", revs},
           {"thrust_per_m", r.thrust_per_m},
           {"cl", r.cl},
           {"cn", r.cn}});
    }
    j["history"] = nlohmann::json::array();
    for (const TightRevolution& rev : result_.history) {
      nlohmann::json rotors = nlohmann::json::array();
      for (const TightRotorRevolution& m : rev.rotors)
        rotors.push_back(revolution_json(m));
      j["history"].push_back({{"revolution", rev.revolution},
                              {"time_s", rev.time_s},
                              {"change", finite_or_null(rev.change)},
                              {"trim_residual", finite_or_null(rev.trim_residual)},
                              {"rotors", rotors}});
    }
    j["history_rows"] = history_rows_;
    // The last step's elements and forces: the resumed lattice gets them set again.
    nlohmann::json last = nlohmann::json::array();
    for (std::size_t n = 0; n < elements_.size(); ++n) {
      const lbm::LineElement& e = elements_[n];
      const Eigen::Vector3d& f = last_forces_[n];
      last.push_back({e.position_m.x(), e.position_m.y(), e.position_m.z(), e.chord_axis.x(),
                      e.chord_axis.y(), e.chord_axis.z(), e.thickness_axis.x(),
                      e.thickness_axis.y(), e.thickness_axis.z(), e.span_axis.x(), e.span_axis.y(),
                      e.span_axis.z(), e.span_width_m, e.chord_m, f.x(), f.y(), f.z()});
    }
    j["last_step_elements"] = last;
    if (trim_) {
      const MarchTrim& t = *trim_;
      nlohmann::json jac = nlohmann::json::array();
      for (Eigen::Index row = 0; row < t.jacobian.rows(); ++row) {
        std::vector<double> values(static_cast<std::size_t>(t.jacobian.cols()));
        for (Eigen::Index col = 0; col < t.jacobian.cols(); ++col)
          values[static_cast<std::size_t>(col)] = t.jacobian(row, col);
        jac.push_back(values);
      }
      auto vec = [](const Eigen::VectorXd& v) { return std::vector<double>(v.begin(), v.end()); };
      j["trim"] = {{"x", vec(t.x)},
                   {"jacobian", jac},
                   {"filter_primed", t.filter->primed()},
                   {"filter_state", t.filter->state()},
                   {"filtered", vec(t.filtered)},
                   {"scaled_residual", vec(t.scaled_residual)},
                   {"revolutions_since_update", t.revolutions_since_update},
                   {"updates", t.updates},
                   {"in_tolerance", t.in_tolerance},
                   {"start_trim", result_.start_trim}};
    }
    airloads::write_text_file_atomically(tmp / "state.json", j.dump() + "\n");
    fs::remove_all(old);
    if (fs::exists(dir)) fs::rename(dir, old);
    fs::rename(tmp, dir);
    fs::remove_all(old);
  }

  // The state of save_restart back, the flow rebuilt as it was and its lattice file loaded.
  void resume() {
    const std::filesystem::path file = restart_path() / "state.json";
    if (!std::filesystem::exists(file))
      throw RestartError(file.string(), "", "no restart",
                         "a restart written by a tight run of this case (run it without --resume "
                         "first)");
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(airloads::read_text_file(file));
    } catch (const nlohmann::json::exception& e) {
      throw RestartError(file.string(), "", e.what(), "the JSON written by a tight run");
    }
    if (j.value("format", std::string()) != restart_format ||
        j.value("version", 0) != restart_version)
      throw RestartError(
          file.string(), "/format", j.value("format", std::string("?")),
          std::string(restart_format) + " version " + std::to_string(restart_version));
    if (j.at("case_hash").get<std::string>() != hash_)
      throw RestartError(file.string(), "/case_hash", j.at("case_hash").get<std::string>(),
                         "the hash of " + c_.file.string() +
                             " (the restart was written by another case or another version of it)");
    try {
      restore(j);
    } catch (const nlohmann::json::exception& e) {
      throw RestartError(file.string(), "", e.what(), "the JSON written by a tight run");
    }
  }

  void restore(const nlohmann::json& j) {
    models_ = march_models(c_);
    start_thrust_N_ = j.at("start_thrust_N").get<std::vector<double>>();
    const nlohmann::json& rotors = j.at("rotors");
    if (rotors.size() != c_.rotors.size())
      throw RestartError(restart_path().string(), "/rotors", std::to_string(rotors.size()),
                         std::to_string(c_.rotors.size()) + " rotors");
    for (std::size_t i = 0; i < c_.rotors.size(); ++i) {
      const nlohmann::json& jr = rotors.at(i);
      const std::vector<double> u = jr.at("controls_rad").get<std::vector<double>>();
      comprehensive::Controls controls;
      controls.collective_rad = u.at(0);
      controls.cyclic_cos_rad = u.at(1);
      controls.cyclic_sin_rad = u.at(2);
      start_states_.push_back(state_of(jr.at("start")));
      MarchedRotor r = make_rotor(i, controls, start_states_.back());
      comprehensive::RotorState now;
      now.coordinates = jr.at("coordinates").get<std::vector<double>>();
      now.coordinate_rates = jr.at("coordinate_rates").get<std::vector<double>>();
      r.march->restore(now, jr.at("time_s").get<double>());
      r.circulation_m2_s = jr.at("circulation_m2_s").get<std::vector<std::vector<double>>>();
      r.correction_m_s = jr.at("correction_m_s").get<std::vector<std::vector<double>>>();
      r.lift_axis = vectors_of(jr.at("lift_axis"));
      for (const auto& m : jr.at("revolutions"))
        r.revolutions.push_back(revolution_of(m));
      r.thrust_per_m = jr.at("thrust_per_m").get<std::vector<std::vector<double>>>();
      r.cl = jr.at("cl").get<std::vector<std::vector<double>>>();
      r.cn = jr.at("cn").get<std::vector<std::vector<double>>>();
      rotors_.push_back(std::move(r));
    }
    build_flow();
    flow_->load_restart(restart_path() / "lattice.rclbm");
    for (const auto& v : j.at("last_step_elements")) {
      const std::vector<double> x = v.get<std::vector<double>>();
      lbm::LineElement e;
      e.position_m = Eigen::Vector3d(x.at(0), x.at(1), x.at(2));
      e.chord_axis = Eigen::Vector3d(x.at(3), x.at(4), x.at(5));
      e.thickness_axis = Eigen::Vector3d(x.at(6), x.at(7), x.at(8));
      e.span_axis = Eigen::Vector3d(x.at(9), x.at(10), x.at(11));
      e.span_width_m = x.at(12);
      e.chord_m = x.at(13);
      elements_.push_back(e);
      last_forces_.emplace_back(x.at(14), x.at(15), x.at(16));
    }
    if (!elements_.empty()) {
      (void)flow_->sample_line_elements(elements_);
      flow_->set_line_element_forces(last_forces_);
    }
    if (flow_->time_step() != j.at("lattice_time_step").get<std::int64_t>())
      throw RestartError((restart_path() / "lattice.rclbm").string(), "time step",
                         std::to_string(flow_->time_step()),
                         std::to_string(j.at("lattice_time_step").get<std::int64_t>()) +
                             " (the state.json beside it)");
    steps_ = j.at("steps").get<std::int64_t>();
    revolution_ = j.at("revolution").get<int>();
    revolution_start_ = j.at("revolution_start").get<std::int64_t>();
    next_row_ = j.at("next_row").get<std::int64_t>();
    first_comparable_ = j.at("first_comparable").get<std::size_t>();
    fresh_ = j.at("fresh").get<bool>();
    finished_ = j.at("finished").get<bool>();
    result_.converged = j.at("converged").get<bool>();
    for (const auto& h : j.at("history")) {
      TightRevolution rev;
      rev.revolution = h.at("revolution").get<int>();
      rev.time_s = h.at("time_s").get<double>();
      rev.change = number_or(h.at("change"), std::numeric_limits<double>::infinity());
      rev.trim_residual =
          number_or(h.at("trim_residual"), std::numeric_limits<double>::quiet_NaN());
      for (const auto& m : h.at("rotors"))
        rev.rotors.push_back(revolution_of(m));
      result_.history.push_back(rev);
    }
    history_rows_ = j.at("history_rows").get<std::vector<std::string>>();
    if (c_.trim && !c_.trim->targets.empty()) {
      const nlohmann::json& jt = j.at("trim");
      MarchTrim t;
      t.targets = c_.trim->targets;
      t.unknowns = c_.trim->unknowns;
      const auto jac = jt.at("jacobian").get<std::vector<std::vector<double>>>();
      t.jacobian.resize(static_cast<Eigen::Index>(jac.size()),
                        static_cast<Eigen::Index>(jac.empty() ? 0 : jac.front().size()));
      for (std::size_t row = 0; row < jac.size(); ++row)
        for (std::size_t col = 0; col < jac[row].size(); ++col)
          t.jacobian(static_cast<Eigen::Index>(row), static_cast<Eigen::Index>(col)) =
              jac[row][col];
      auto vec = [](const nlohmann::json& v) {
        const std::vector<double> x = v.get<std::vector<double>>();
        return Eigen::VectorXd(
            Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size())));
      };
      t.x = vec(jt.at("x"));
      t.filtered = vec(jt.at("filtered"));
      t.scaled_residual = vec(jt.at("scaled_residual"));
      t.revolutions_since_update = jt.at("revolutions_since_update").get<int>();
      t.updates = jt.at("updates").get<int>();
      t.in_tolerance = jt.at("in_tolerance").get<bool>();
      result_.start_trim = jt.at("start_trim");
      trim_ = std::move(t);
      double omega_max = 0.0;
      for (const MarchedRotor& r : rotors_)
        omega_max = std::max(omega_max, r.omega_rad_s);
      make_filter(omega_max, flow_->time_step_s());
      trim_->filter->set_state(jt.at("filter_primed").get<bool>(),
                               jt.at("filter_state").get<std::vector<std::array<double, 2>>>());
    }
    resumed_ = true;
    result_.resumed = true;
    result_.resumed_at_revolution = revolution_;
    result_.revolutions = revolution_;
    result_.steps = steps_;
  }

  void record_history_row(std::int64_t step, double time_s) {
    std::string row = std::to_string(step) + "," + number(time_s);
    for (const MarchedRotor& r : rotors_) {
      double psi = r.march->azimuth_rad();
      psi -= two_pi * std::floor(psi / two_pi);
      const Eigen::Vector3d& F = r.march->hub_force_N();
      const Eigen::Vector3d& M = r.march->hub_moment_Nm();
      row += "," + number(tight_deg_per_rad * psi) + "," + number(r.march->thrust_N()) + "," +
             number(r.march->torque_Nm()) + "," + number(r.march->thrust_N() / r.force_unit_N) +
             "," + number(F.x()) + "," + number(F.y()) + "," + number(M.x()) + "," + number(M.y());
      for (const comprehensive::MarchBlade& b : r.march->blades())
        row += "," + number(tight_deg_per_rad * b.angles.flap_rad) + "," +
               number(tight_deg_per_rad * b.angles.lag_rad);
    }
    history_rows_.push_back(std::move(row));
  }

  void make_filter(double omega_max, double dt) {
    // The filter runs at the exchange rate; its cutoff in per rev of the fastest rotor.
    trim_->filter.emplace(static_cast<Eigen::Index>(trim_->targets.size()),
                          settings_.filter_cutoff_per_rev * omega_max / two_pi,
                          1.0 / (settings_.exchange_interval_steps * dt));
  }

  void march() {
    const double dt = flow_->time_step_s();
    const int k = settings_.exchange_interval_steps;
    double omega_max = 0.0;
    for (const MarchedRotor& r : rotors_)
      omega_max = std::max(omega_max, r.omega_rad_s);
    const auto steps_per_revolution =
        static_cast<std::int64_t>(std::ceil(two_pi / (omega_max * dt)));
    result_.steps_per_revolution = steps_per_revolution;
    result_.time_step_s = dt;
    if (!resumed_) {
      fresh_ = flow_->time_step() == 0;
      first_comparable_ = fresh_ ? 1 : 0;  // the ramp's revolution is not periodic
      if (trim_) make_filter(omega_max, dt);
    }
    const bool fresh = fresh_;
    const std::int64_t max_steps =
        static_cast<std::int64_t>(settings_.max_revolutions) * steps_per_revolution;
    std::int64_t& steps = steps_;
    std::int64_t& revolution_start = revolution_start_;
    std::int64_t& next_row = next_row_;
    int& revolution = revolution_;
    const std::int64_t first_step = steps;
    const auto wall_start = std::chrono::steady_clock::now();
    while (!finished_ && steps < max_steps) {
      const double ramp = fresh ? std::min(1.0, static_cast<double>(steps + 1) /
                                                    static_cast<double>(steps_per_revolution))
                                : 1.0;
      exchange(ramp);
      if (trim_) trim_->filtered = trim_->filter->filter(target_sample());
      const double time_s = static_cast<double>(steps) * dt;
      if (steps >= next_row) {
        record_history_row(steps, time_s);
        next_row += settings_.history_interval_steps;
      }
      accumulate(static_cast<double>(k));
      for (int j = 0; j < k; ++j) {
        if (j > 0) {  // the held loads on blades turned on with the shaft
          elements_.clear();
          for (const MarchedRotor& r : rotors_)
            append_elements(r, r.omega_rad_s * dt * j, elements_);
          (void)flow_->sample_line_elements(elements_);
        }
        last_forces_.clear();
        for (const MarchedRotor& r : rotors_)
          append_forces(r, r.omega_rad_s * dt * j, ramp, last_forces_);
        flow_->step_line_elements(last_forces_);
      }
      for (MarchedRotor& r : rotors_)
        r.march->advance(k * dt);
      steps += k;
      if (steps - revolution_start >= steps_per_revolution) {
        flow_->check_divergence();
        ++revolution;
        revolution_start = steps;
        double change = close_revolution(revolution, static_cast<double>(steps) * dt);
        const bool trimmed = update_trim(fresh && revolution == 1);
        if (trim_)
          result_.history.back().trim_residual = trim_->scaled_residual.cwiseAbs().maxCoeff();
        if (trim_ && trim_->revolutions_since_update == 0)
          change = std::numeric_limits<double>::infinity();  // controls just changed
        result_.history.back().change = change;
        result_.revolutions = revolution;
        result_.steps = steps;
        result_.converged = change <= settings_.periodic_tolerance && trimmed;
        finished_ = result_.converged || steps >= max_steps;
        write_outputs(false);
        // Before the observer: a failure there leaves this revolution resumable.
        if (finished_ || revolution % settings_.restart_interval_revolutions == 0) save_restart();
        if (observer_.revolution_done)
          observer_.revolution_done(result_.history.back(), settings_.max_revolutions);
      }
    }
    result_.steps = steps;
    steps_this_run_ = steps - first_step;
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    result_.mlups = wall > 0.0 ? flow_->lattice().cell_updates_per_step() *
                                     static_cast<double>(steps_this_run_) / wall / 1e6
                               : 0.0;
    const std::string change =
        result_.history.empty() ? "none" : significant_text(result_.history.back().change, 3);
    if (trim_) {
      nlohmann::json j;
      j["converged"] = trim_->in_tolerance;
      j["updates"] = trim_->updates;
      j["filter_cutoff_per_rev"] = settings_.filter_cutoff_per_rev;
      j["targets"] = nlohmann::json::array();
      for (std::size_t i = 0; i < trim_->targets.size(); ++i) {
        const TrimTarget& target = trim_->targets[i];
        j["targets"].push_back({{"rotor", c_.rotors[*target.rotor].geometry.name},
                                {"value", target.value},
                                {"tolerance", target.tolerance},
                                {"filtered", trim_->filtered(static_cast<Eigen::Index>(i))}});
      }
      result_.trim = j;
      result_.trimmed = trim_->in_tolerance;
    }
    result_.stop_reason = (result_.converged ? "periodic after " : "not periodic after ") +
                          std::to_string(result_.revolutions) + " revolutions (" +
                          std::to_string(steps_per_revolution) + " steps each): change " + change +
                          " (tolerance " + significant_text(settings_.periodic_tolerance, 3) + ")";
    if (trim_)
      result_.stop_reason += std::string(trim_->in_tolerance ? ", trimmed" : ", NOT trimmed") +
                             " (" + std::to_string(trim_->updates) + " control updates)";
    rotor_summaries();
  }

  void rotor_summaries() {
    result_.rotors = nlohmann::json::array();
    const bool axial = c_.flight.speed_m_s == 0.0;
    for (const MarchedRotor& r : rotors_) {
      if (r.revolutions.empty()) continue;
      const std::size_t use = std::min<std::size_t>(
          r.revolutions.size(), static_cast<std::size_t>(settings_.average_revolutions));
      const TightRotorRevolution m = mean_of(r.revolutions, r.revolutions.size() - use, use);
      nlohmann::json j;
      j["name"] = r.name;
      j["CT"] = m.CT;
      j["CQ"] = m.CQ;
      j["FM"] = axial && m.CT > 0.0 && m.CQ > 0.0
                    ? nlohmann::json(std::pow(m.CT, 1.5) / (std::numbers::sqrt2 * m.CQ))
                    : nlohmann::json(nullptr);
      j["thrust_N"] = m.thrust_N;
      j["torque_Nm"] = m.torque_Nm;
      j["power_W"] = m.power_W;
      j["flap_mean_deg"] = m.flap_mean_deg;
      j["flap_cos_deg"] = m.flap_cos_deg;
      j["flap_sin_deg"] = m.flap_sin_deg;
      const comprehensive::Controls& u = r.march->controls();
      j["collective_deg"] = tight_deg_per_rad * u.collective_rad;
      j["cyclic_cos_deg"] = tight_deg_per_rad * u.cyclic_cos_rad;
      j["cyclic_sin_deg"] = tight_deg_per_rad * u.cyclic_sin_rad;
      j["averaged_revolutions"] = use;
      result_.rotors.push_back(j);
    }
  }

  // time_history.csv, revolutions.csv, sectional_loads.csv and (at the end) summary.json in
  // output_dir/tight, each written to a temporary name and renamed.
  void write_outputs(bool final) {
    const std::filesystem::path dir = options_.output_dir / "tight";
    std::filesystem::create_directories(dir);
    result_.files.clear();

    std::string header = "step,time_s";
    for (const MarchedRotor& r : rotors_) {
      header += "," + r.name + ".azimuth_deg," + r.name + ".thrust_N," + r.name + ".torque_Nm," +
                r.name + ".CT," + r.name + ".H_N," + r.name + ".Y_N," + r.name +
                ".roll_moment_Nm," + r.name + ".pitch_moment_Nm";
      for (int b = 1; b <= r.blades(); ++b) {
        const std::string blade = r.name + ".blade_" + std::to_string(b);
        header += "," + blade + ".flap_deg," + blade + ".lag_deg";
      }
    }
    std::string text = header + "\n";
    for (const std::string& row : history_rows_)
      text += row + "\n";
    const std::filesystem::path history = dir / "time_history.csv";
    airloads::write_text_file_atomically(history, text);
    result_.files.push_back(history);

    text = "revolution,time_s,change,trim_residual";
    for (const MarchedRotor& r : rotors_)
      for (const char* q :
           {"thrust_N", "torque_Nm", "power_W", "CT", "CQ", "flap_mean_deg", "flap_cos_deg",
            "flap_sin_deg", "collective_deg", "cyclic_cos_deg", "cyclic_sin_deg"})
        text += "," + r.name + "." + q;
    text += "\n";
    for (std::size_t n = 0; n < result_.history.size(); ++n) {
      const TightRevolution& rev = result_.history[n];
      text += std::to_string(rev.revolution) + "," + number(rev.time_s) + "," +
              (std::isfinite(rev.change) ? number(rev.change) : std::string("inf")) + "," +
              (std::isnan(rev.trim_residual) ? std::string("") : number(rev.trim_residual));
      for (const TightRotorRevolution& m : rev.rotors)
        for (double v :
             {m.thrust_N, m.torque_Nm, m.power_W, m.CT, m.CQ, m.flap_mean_deg, m.flap_cos_deg,
              m.flap_sin_deg, m.collective_deg, m.cyclic_cos_deg, m.cyclic_sin_deg})
          text += "," + number(v);
      text += "\n";
    }
    const std::filesystem::path revolutions = dir / "revolutions.csv";
    airloads::write_text_file_atomically(revolutions, text);
    result_.files.push_back(revolutions);

    // Sectional loads over the last average_revolutions revolutions, all blades.
    text = "rotor,r_R,thrust_N_per_m,cl,cn_Omega_r\n";
    for (const MarchedRotor& r : rotors_) {
      if (r.thrust_per_m.empty()) continue;
      const std::size_t use = std::min<std::size_t>(
          r.thrust_per_m.size(), static_cast<std::size_t>(settings_.average_revolutions));
      const std::vector<double> dT =
          sectional_mean(r.thrust_per_m, r.thrust_per_m.size() - use, use);
      const std::vector<double> cl = sectional_mean(r.cl, r.cl.size() - use, use);
      const std::vector<double> cn = sectional_mean(r.cn, r.cn.size() - use, use);
      const auto& elements = r.march->blades().front().elements;
      for (std::size_t e = 0; e < r.elements(); ++e)
        text += r.name + "," + number(elements[e].r_R) + "," + number(dT[e]) + "," + number(cl[e]) +
                "," + number(cn[e]) + "\n";
    }
    const std::filesystem::path sectional = dir / "sectional_loads.csv";
    airloads::write_text_file_atomically(sectional, text);
    result_.files.push_back(sectional);

    if (!final) return;
    nlohmann::json j;
    j["converged"] = result_.converged;
    j["stop_reason"] = result_.stop_reason;
    j["revolutions"] = result_.revolutions;
    j["steps"] = result_.steps;
    j["steps_per_revolution"] = result_.steps_per_revolution;
    j["exchange_interval_steps"] = settings_.exchange_interval_steps;
    j["time_step_s"] = result_.time_step_s;
    j["wall_time_s"] = result_.wall_time_s;
    j["seconds_per_revolution"] = result_.seconds_per_revolution;
    j["mlups"] = result_.mlups;
    j["rotors"] = result_.rotors;
    if (trim_) {
      j["trim"] = result_.trim;
      j["start_trim"] = result_.start_trim;
    }
    const std::filesystem::path summary = dir / "summary.json";
    airloads::write_text_file_atomically(summary, j.dump(2) + "\n");
    result_.files.push_back(summary);
  }

  const Case& c_;
  const TightRunOptions& options_;
  const TightRunObserver& observer_;
  const TightCouplingSettings& settings_;
  std::vector<comprehensive::RotorModel> models_;  // the marches hold on to them
  std::optional<MarchTrim> trim_;
  // The revolution from which the periodicity windows may start: after the ramp and after the
  // last control update.
  std::size_t first_comparable_ = 0;
  std::vector<MarchedRotor> rotors_;
  std::vector<double> start_thrust_N_;
  std::unique_ptr<lbm::ActuatorDiskFlow> flow_;
  double les_core_m_ = 0.0;
  std::vector<lbm::LineElement> elements_;               // of the last lattice step
  std::vector<Eigen::Vector3d> last_forces_;             // ... and its forces on the blades
  std::vector<comprehensive::RotorState> start_states_;  // each march's start (the restart's)
  std::string hash_;                                     // of the case text
  // Where the march stands (the restart's counters).
  std::int64_t steps_ = 0, revolution_start_ = 0, next_row_ = 0, steps_this_run_ = 0;
  int revolution_ = 0;
  bool fresh_ = true, resumed_ = false, finished_ = false;
  std::vector<Eigen::Vector3d> air_;
  std::vector<std::string> history_rows_;
  TightRunResult result_;
};

}  // namespace

TightRunResult run_tight(const Case& c, const TightRunOptions& options,
                         const TightRunObserver& observer) {
  return TightRun(c, options, observer).run();
}

}  // namespace rotorcouple::coupler
