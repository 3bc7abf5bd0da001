// The coupled loop (coupler/coupled_run.hpp) with a CFD that is physics, not a stub: a
// blade-element evaluation on the exchange grid with its own uniform momentum inflow including
// an induced-power factor, λ = κ sqrt(C_T/2) with κ = 1.15 (the factor of modified momentum
// theory for a real rotor; Leishman, Principles of Helicopter Aerodynamics 2006, ch. 2), where
// the comprehensive model uses the ideal Glauert inflow λ = sqrt(C_T/2). The CFD's larger inflow
// lowers its loads, so the delta airloads are non-trivial, and the coupled fixed point is known
// independently: the collective at which this "CFD" alone gives the target C_T (bisection).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>
#include <random>

#include "airloads/angle_units.hpp"
#include "airloads/disk_field.hpp"
#include "airloads/text_file.hpp"
#include "coupler/case.hpp"
#include "coupler/cfd_setup.hpp"
#include "coupler/comprehensive_setup.hpp"
#include "coupler/coupled_run.hpp"
#include "coupler/restart_state.hpp"

namespace {
namespace fs = std::filesystem;
using namespace rotorcouple;
using rotorcouple::airloads::rad_per_deg;

// ---- the momentum-theory CFD ------------------------------------------------------------------

struct MomentumSolution {
  airloads::AirloadMap airloads;
  double inflow_ratio = 0.0;
  double thrust_N = 0.0, torque_Nm = 0.0, CT = 0.0;
  int iterations = 0;
};

constexpr double induced_power_factor = 1.15;

// Blade element loads on the grid at uniform inflow λ, with the momentum balance
// λ = κ sqrt(C_T/2) iterated from lambda_start. Quasi-steady 2-D sections (airfoil table), U_T = Ω
// r, U_P = λ Ω R (hover: no flapping terms in U_P), pitch θ0 + twist + θ1c cos ψ + θ1s sin ψ.
MomentumSolution momentum_bet(const airloads::RotorGeometry& geometry,
                              const airloads::AirfoilTable& airfoil, double omega_rad_s,
                              double collective_rad, double cyclic_cos_rad, double cyclic_sin_rad,
                              const airloads::AtmosphereState& air, const airloads::DiskGrid& grid,
                              double lambda_start) {
  const double R = geometry.radius_m, a = air.speed_of_sound_m_s, rho = air.density_kg_m3;
  const double tip_speed = omega_rad_s * R;
  const Eigen::ArrayXd span = airloads::span_weights(grid), moment = airloads::moment_weights(grid);
  MomentumSolution s;
  s.airloads = airloads::AirloadMap::zeros(grid);
  double lambda = lambda_start;
  for (int it = 0; it < 500; ++it) {
    double thrust = 0.0, torque = 0.0;
    for (std::size_t k = 0; k < grid.n_psi(); ++k) {
      const double psi = grid.psi_rad(k);
      for (std::size_t i = 0; i < grid.n_r(); ++i) {
        const double r = grid.r_R(i);
        const double theta = collective_rad + geometry.twist_rad(r) +
                             cyclic_cos_rad * std::cos(psi) + cyclic_sin_rad * std::sin(psi);
        const double ut = tip_speed * r, up = lambda * tip_speed;
        const double phi = std::atan2(up, ut), alpha = theta - phi;
        const double m2 = (ut * ut + up * up) / (a * a);
        const airloads::AirfoilCoefficients c = airfoil.coefficients(alpha, std::sqrt(m2));
        const auto ii = static_cast<Eigen::Index>(i), kk = static_cast<Eigen::Index>(k);
        const double cn = c.cl * std::cos(alpha) + c.cd * std::sin(alpha);
        const double cc = c.cd * std::cos(alpha) - c.cl * std::sin(alpha);
        s.airloads.M2cn(ii, kk) = m2 * cn;
        s.airloads.M2cc(ii, kk) = m2 * cc;
        s.airloads.M2cm(ii, kk) = m2 * c.cm;
        // Per span, over 1/2 rho a^2 c: thrust N' cos θ - C' sin θ, in-plane drag N' sin θ + C' cos
        // θ.
        const double q_c = 0.5 * rho * a * a * geometry.chord_m(r);
        const double t_per_span = q_c * (m2 * cn * std::cos(theta) - m2 * cc * std::sin(theta));
        const double d_per_span = q_c * (m2 * cn * std::sin(theta) + m2 * cc * std::cos(theta));
        thrust += span[ii] * R * t_per_span;
        torque += moment[ii] * R * R * d_per_span;
      }
    }
    const double blades_per_psi = geometry.blades / static_cast<double>(grid.n_psi());
    s.thrust_N = blades_per_psi * thrust;
    s.torque_Nm = blades_per_psi * torque;
    s.CT = s.thrust_N / (rho * std::numbers::pi * R * R * tip_speed * tip_speed);
    const double next =
        0.5 * lambda + 0.5 * induced_power_factor * std::sqrt(std::max(s.CT, 0.0) / 2.0);
    s.iterations = it + 1;
    const bool done = std::abs(next - lambda) <= 1e-15;
    lambda = next;
    if (done) break;
  }
  s.inflow_ratio = lambda;
  return s;
}

class MomentumCfd final : public adapters::CfdAdapter {
 public:
  // fail_at_run: throw a CfdError in that run (1-based), as a crashed CFD would.
  explicit MomentumCfd(std::optional<int> fail_at_run = std::nullopt) : fail_at_(fail_at_run) {}
  // An unsteady CFD's sampling error: every c_CFD entry times (1 + relative x a standard normal
  // number drawn afresh in every run), and, if `report`, that error's standard deviation as the
  // result's standard error with the run marked statistically stationary.
  void add_noise(double relative, bool report) {
    noise_ = relative;
    report_noise_ = report;
  }
  std::string name() const override { return "momentum-theory test CFD"; }

  adapters::CfdResult run(const adapters::CfdRequest& request,
                          const adapters::CfdProgressCallback& progress) override {
    ++runs_;
    if (fail_at_ && runs_ == *fail_at_)
      throw adapters::CfdError("memory adapter", "simulated crash");
    adapters::CfdResult out;
    std::vector<double> lambdas;
    for (std::size_t i = 0; i < request.rotors.size(); ++i) {
      const airloads::RotorDiskState& s = request.rotors[i];
      // Restarts from its last inflow, as a CFD restarts from its last field: the result depends
      // on the state in the last bits, so a resume that lost it would show.
      const double start = i < lambda_.size() ? lambda_[i] : 0.05;
      const MomentumSolution m =
          momentum_bet(s.geometry, s.airfoils.begin()->second, s.omega_rad_s, s.collective_rad,
                       s.cyclic_cos_rad, s.cyclic_sin_rad, request.flow.atmosphere, s.grid, start);
      airloads::RotorDiskResult r;
      r.airloads = m.airloads;
      r.inflow = airloads::InflowMap::zeros(s.grid);
      r.inflow.inflow_ratio.setConstant(m.inflow_ratio);
      r.thrust_N = m.thrust_N;
      r.torque_Nm = m.torque_Nm;
      r.CT = m.CT;
      r.inflow_ratio_mean = m.inflow_ratio;
      if (noise_ > 0.0) add_sampling_error(r);
      out.rotors.push_back(std::move(r));
      out.diagnostics.steps += m.iterations;
      lambdas.push_back(m.inflow_ratio);
    }
    lambda_ = lambdas;
    out.diagnostics.converged = true;
    out.diagnostics.stationary = noise_ > 0.0 && report_noise_;
    out.diagnostics.message = "momentum balance to 1e-15";
    if (progress) progress({out.diagnostics.steps, 500, 0.0, 1e-15, 0.0});
    return out;
  }
  void add_sampling_error(airloads::RotorDiskResult& r) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(runs_));
    std::normal_distribution<double> normal;
    airloads::TimeAverageError e;
    e.airloads = airloads::AirloadMap::zeros(r.airloads.grid);
    for (auto [field, error] : {std::pair{&r.airloads.M2cn, &e.airloads.M2cn},
                                {&r.airloads.M2cc, &e.airloads.M2cc},
                                {&r.airloads.M2cm, &e.airloads.M2cm}}) {
      *error = noise_ * field->abs();
      for (Eigen::Index k = 0; k < field->size(); ++k)
        (*field)(k) *= 1.0 + noise_ * normal(rng);
    }
    if (report_noise_) r.standard_error = std::move(e);
  }
  void save_state(const fs::path& dir) const override {
    fs::create_directories(dir);
    nlohmann::json j = {{"runs", runs_}, {"lambda", lambda_}};
    airloads::write_text_file_atomically(dir / "momentum.json", j.dump());
  }
  void restore_state(const fs::path& dir) override {
    const auto j = nlohmann::json::parse(airloads::read_text_file(dir / "momentum.json"));
    runs_ = j.at("runs").get<int>();
    lambda_ = j.at("lambda").get<std::vector<double>>();
  }
  int runs() const { return runs_; }

 private:
  std::optional<int> fail_at_;
  int runs_ = 0;
  std::vector<double> lambda_;
  double noise_ = 0.0;
  bool report_noise_ = false;
};

// ---- the case ----------------------------------------------------------------------------------

// Caradonna-Tung geometry (examples/caradonna-tung/hover-8deg.json) on a coarse discretisation,
// trimmed to C_T = 0.00459 with tight trim and periodicity tolerances so that the coupling
// tolerances below are reachable (the trim's C_T tolerance 1e-10 is 2e-8 relative).
std::string case_text(const std::string& acceleration, int max_cycles,
                      const std::string& mode = "delta-airloads", bool two_rotors = false) {
  auto rotor = [](const std::string& name, double y) {
    return R"({"name": ")" + name + R"(", "blades": 2, "radius_m": 1.143, "root_cutout_m": 0.2286,
      "rpm": 1250, "rotation": "ccw", "position_m": [0.0, )" +
           std::to_string(y) + R"(, 0.0],
      "controls": {"collective_deg": 8.0},
      "hub": {"type": "hingeless", "flap_hinge_offset_m": 0.0, "flap_spring_Nm_rad": 115000.0,
              "precone_deg": 0.5},
      "blade": {"lock_number": 3.0, "sections": [
        {"r_R": 0.2, "chord_m": 0.1905, "twist_deg": 0.0, "airfoil": "naca0012"},
        {"r_R": 1.0, "chord_m": 0.1905, "twist_deg": 0.0, "airfoil": "naca0012"}]},
      "airfoils": {"naca0012": "../data/naca0012.c81"},
      "tip_loss": {"model": "none"}})";
  };
  std::string rotors = rotor("main", 0.0);
  std::string targets =
      R"({"quantity": "CT", "rotor": "main", "value": 0.00459, "tolerance": 1e-10})";
  std::string unknowns =
      R"({"control": "collective", "rotor": "main", "initial_deg": 8.0, "min_deg": 0.0, "max_deg": 20.0})";
  if (two_rotors) {
    rotors += ", " + rotor("second", 4.0);
    targets += R"(, {"quantity": "CT", "rotor": "second", "value": 0.004, "tolerance": 1e-10})";
    unknowns +=
        R"(, {"control": "collective", "rotor": "second", "initial_deg": 8.0, "min_deg": 0.0, "max_deg": 20.0})";
  }
  std::string accel = R"({"method": ")" + acceleration + "\"";
  if (acceleration != "none") accel += R"(, "relaxation": 0.5)";
  accel += "}";
  return R"({"name": "coupled-test",
    "atmosphere": {"altitude_m": 0.0, "temperature_offset_K": 0.89},
    "flight": {"speed_m_s": 0.0, "disk_angle_deg": 0.0},
    "rotors": [)" +
         rotors + R"(],
    "comprehensive": {"inflow": ")" +
         std::string(mode == "inflow" ? "external" : "uniform") +
         R"(", "azimuth_steps": 24, "radial_elements": 16,
                      "radial_spacing": "uniform", "periodic_tolerance_deg": 1e-7,
                      "max_revolutions": 60},
    "trim": {"solver": "newton", "targets": [)" +
         targets + R"(], "unknowns": [)" + unknowns + R"(],
             "max_iterations": 30, "jacobian_step_deg": 0.01},
    "cfd": {"solver": "lbm"},
    "coupling": {"mode": ")" +
         mode + R"(", "max_cycles": )" + std::to_string(max_cycles) + R"(, "acceleration": )" +
         accel + R"(,
                 "tolerance": {"controls_deg": 1e-5, "airload_relative": 1e-6}}})";
}

const fs::path case_path =
    fs::path(ROTORCOUPLE_SOURCE_DIR) / "examples" / "caradonna-tung" / "coupled-test.json";

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() /
                     ("rotorcouple-coupled-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

coupler::CoupledRunOptions options_for(const fs::path& out, const std::string& text,
                                       bool resume = false) {
  coupler::CoupledRunOptions o;
  o.output_dir = out;
  o.resume = resume;
  o.case_text = text;
  o.run_gnuplot = false;  // rendering is tested once, below
  return o;
}

// The coupled fixed point solved directly, without the coupler: for a collective θ,
// Δc(θ) = c_CFD(θ) − c_LL(θ, Δc) by fixed-point iteration at fixed θ (c_LL depends on Δc only
// through the blade motion, which the stiff hub keeps small, so a few iterations converge), then
// a root find on θ for C_T,model(θ, Δc(θ)) = target. The same building blocks as the coupled run
// (model and CFD), a different algorithm.
double direct_fixed_point_collective(const coupler::Case& c, std::size_t rotor, double target_CT) {
  const coupler::RotorDefinition& r = c.rotors.at(rotor);
  const std::vector<comprehensive::RotorModel> models = coupler::make_rotor_models(c);
  const comprehensive::FlightCondition flight = coupler::rotor_flight_condition(c, rotor);
  const airloads::DiskGrid grid = coupler::exchange_grid(c, rotor);
  auto model_CT = [&](double theta) {
    const airloads::AirloadMap c_cfd =
        momentum_bet(r.geometry, r.airfoils.begin()->second, r.omega_rad_s, theta, 0.0, 0.0,
                     c.atmosphere.state, grid, 0.05)
            .airloads;
    airloads::AirloadMap delta = airloads::AirloadMap::zeros(grid);
    comprehensive::SolveOptions options;
    options.output_grid = grid;
    options.delta_airloads = &delta;
    comprehensive::RotorSolution s;
    for (int k = 0; k < 50; ++k) {
      s = models[rotor].solve({theta, 0.0, 0.0}, flight, options);
      const airloads::AirloadMap next = c_cfd - *s.lifting_line_airloads;
      const double change = airloads::max_abs(next - delta);
      delta = next;
      if (change < 1e-13) break;
    }
    return models[rotor].solve({theta, 0.0, 0.0}, flight, options).CT;
  };
  // Secant iteration on θ (C_T is smooth and nearly linear in θ: a few steps reach 1e-12 rad).
  double x0 = 6.0 * rad_per_deg, x1 = 7.0 * rad_per_deg;
  double f0 = model_CT(x0) - target_CT, f1 = model_CT(x1) - target_CT;
  for (int k = 0; k < 30 && std::abs(x1 - x0) > 1e-12; ++k) {
    const double x2 = x1 - f1 * (x1 - x0) / (f1 - f0);
    x0 = x1;
    f0 = f1;
    x1 = x2;
    f1 = model_CT(x1) - target_CT;
  }
  return x1;
}

struct CaseRun {
  coupler::Case c;
  std::string text;
  coupler::CoupledRunResult result;
};

CaseRun run_case(const std::string& text, const fs::path& out) {
  CaseRun r{coupler::parse_case(text, case_path), text, {}};
  MomentumCfd cfd;
  r.result = coupler::run_coupled(r.c, cfd, options_for(out, text));
  return r;
}

double final_collective_rad(const coupler::CoupledRunResult& r, std::size_t rotor = 0) {
  return r.history.back().rotors.at(rotor).collective_rad;
}

}  // namespace

TEST(CoupledRun, ConvergesToTheMomentumTheoryFixedPoint) {
  const fs::path out = scratch("iqn");
  const CaseRun run = run_case(case_text("iqn-ils", 20), out);
  const coupler::CoupledRunResult& r = run.result;
  ASSERT_TRUE(r.converged) << r.stop_reason;
  EXPECT_EQ(r.cycles, static_cast<int>(r.history.size()));
  EXPECT_LE(r.cycles, 10);
  // Cycle 0 trims with the model's ideal inflow, so its collective is off the coupled one. The
  // coupled fixed point solved directly: the airload tolerance 1e-6 and the control tolerance
  // 1e-5 deg bound the distance of the last cycle from it to ~1e-5 deg; 1e-4 deg is the test.
  const double expected = direct_fixed_point_collective(run.c, 0, 0.00459);
  EXPECT_NEAR(final_collective_rad(r) / rad_per_deg, expected / rad_per_deg, 1e-4);
  EXPECT_GT(std::abs(r.history.front().rotors[0].collective_rad - expected) / rad_per_deg, 0.05)
      << "cycle 0 should differ from the fixed point, else the test shows nothing";
  // The CFD's own thrust differs from the model's by how the two integrate the same map over
  // the span (exchange stations vs element midpoints; the map is clamped beyond the outermost
  // elements): a discretisation property, 0.6 % on this coarse 16-station grid.
  EXPECT_NEAR(r.history.back().rotors[0].cfd_CT, 0.00459, 0.00459 * 0.01);
  EXPECT_NEAR(r.rotors.at(0).at("CT").get<double>(), 0.00459, 1e-9);
  // Like with like (coupler/history.hpp): c_total and c_CFD integrated by one rule on the
  // exchange grid agree as closely as the maps do. The relative airload residual is below 1e-6
  // here; 1e-5 of CT leaves room for its weighting (the CT integral weights the tip more).
  const coupler::RotorCycleRecord& last = r.history.back().rotors[0];
  EXPECT_NEAR(last.exchange_total_CT, last.exchange_cfd_CT, 1e-5 * last.exchange_cfd_CT);
  EXPECT_GT(std::abs(last.exchange_total_CT - last.CT), 1e-3 * last.CT)
      << "the model's own integral should differ by its quadrature, else the test shows nothing";
  // Everything of the last cycle is on disk.
  for (const char* f :
       {"history.csv", "history.json", "maps/main_c_cfd.csv", "maps/main_c_total.csv",
        "maps/main_delta_c.csv", "maps/main_inflow_cfd.csv", "plots/convergence.gp",
        "plots/disk_main.dat", "restart/state.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto history = nlohmann::json::parse(airloads::read_text_file(out / "history.json"));
  EXPECT_EQ(history.at("history").size(), r.history.size());
  // One CSV line per cycle (one rotor) plus the header.
  std::ifstream csv(out / "history.csv");
  int lines = 0;
  for (std::string line; std::getline(csv, line);)
    ++lines;
  EXPECT_EQ(lines, r.cycles + 1);
  fs::remove_all(out);
}

TEST(CoupledRun, ANoisyStationaryCfdConvergesOnItsNoiseFloorOnlyWhenItReportsTheNoise) {
  // A CFD whose c_CFD carries a fresh 1e-3 relative sampling error in every run: the residual
  // at the fixed point is the difference of two runs' errors, |r| ~ sqrt(2) 1e-3, far above the
  // case's tolerance 1e-6. Reported as the standard error of a stationary result, the tolerance
  // becomes the floor 2 x 1e-3 and the run converges (noise-limited, stationary in the history);
  // unreported, the same run cannot converge and stops at its cycle limit. (Controls tolerance
  // 0.01 deg: the trim follows the noise of CT, about 1e-3 / sqrt(number of entries).)
  std::string text = case_text("none", 12);
  const std::string strict = R"("controls_deg": 1e-5)";
  text.replace(text.find(strict), strict.size(), R"("controls_deg": 0.01)");
  for (const bool report : {true, false}) {
    const fs::path out = scratch(report ? "noise-reported" : "noise-unreported");
    const coupler::Case c = coupler::parse_case(text, case_path);
    MomentumCfd cfd;
    cfd.add_noise(1e-3, report);
    const coupler::CoupledRunResult r = coupler::run_coupled(c, cfd, options_for(out, text));
    const coupler::CycleRecord& last = r.history.back();
    const coupler::MeasureResult* airloads = last.measure("airloads");
    ASSERT_NE(airloads, nullptr);
    if (report) {
      ASSERT_TRUE(r.converged) << r.stop_reason;
      EXPECT_LE(r.cycles, 6);
      EXPECT_TRUE(airloads->noise_limited);
      EXPECT_NEAR(airloads->noise, 1e-3, 2e-4);  // the reported error in the coupler's norm
      EXPECT_DOUBLE_EQ(airloads->tolerance, 2.0 * airloads->noise);
      EXPECT_DOUBLE_EQ(airloads->tolerance_requested, 1e-6);
      EXPECT_GT(airloads->value, 1e-6);  // met by the floor, not by the tolerance
      EXPECT_TRUE(last.cfd_stationary);
      const auto history = nlohmann::json::parse(airloads::read_text_file(out / "history.json"));
      const auto& measure = history.at("history").back().at("measures").at(1);
      EXPECT_TRUE(measure.at("noise_limited").get<bool>());
      EXPECT_TRUE(history.at("history").back().at("cfd").at("stationary").get<bool>());
      EXPECT_NEAR(history.at("history")
                      .back()
                      .at("rotors")
                      .at(0)
                      .at("cfd")
                      .at("airload_noise_relative")
                      .get<double>(),
                  airloads->noise, 1e-12);
    } else {
      EXPECT_FALSE(r.converged);
      EXPECT_EQ(r.cycles, 12);
      EXPECT_FALSE(airloads->noise_limited);
      EXPECT_TRUE(std::isnan(airloads->noise));
      EXPECT_GT(airloads->value, 1e-4);
    }
    fs::remove_all(out);
  }
}

TEST(CoupledRun, AnUnreportedCycleToCycleNoiseIsAveragedOverCyclesToTheFixedPoint) {
  // The LBM's failure at 24 cells/R (docs/coupler.md §2.2): consecutive CFD runs differ by more
  // than any error the CFD reports. Here c_CFD carries a fresh 3e-3 relative error every run and
  // reports none, so there is no floor; the tolerance 2e-3 is below one cycle's noise. With the
  // averaging ("auto") the residual's first growth starts it, Δc becomes the mean of the cycles'
  // corrections and the run converges once the mean's standard error is below 2e-3 (3 samples:
  // 3e-3 / √3 = 1.7e-3), at the collective of the noise-free fixed point (the map's noise
  // averages out of C_T: 3e-3 over 3 x 24 x 16 entries moves the collective by < 1e-3 deg, the
  // bound below is the controls tolerance). With "never" it cannot converge.
  std::string text = case_text("iqn-ils", 15);
  const std::string strict = R"("controls_deg": 1e-5, "airload_relative": 1e-6})";
  for (const std::string start : {"auto", "never"}) {
    std::string t = text;
    t.replace(t.find(strict), strict.size(),
              R"("controls_deg": 0.01, "airload_relative": 2e-3}, "averaging": {"start": ")" +
                  start + R"("})");
    const fs::path out = scratch("averaging-" + start);
    const coupler::Case c = coupler::parse_case(t, case_path);
    MomentumCfd cfd;
    cfd.add_noise(3e-3, false);
    const coupler::CoupledRunResult r = coupler::run_coupled(c, cfd, options_for(out, t));
    const coupler::CycleRecord& last = r.history.back();
    const coupler::MeasureResult* airloads = last.measure("airloads");
    ASSERT_NE(airloads, nullptr);
    if (start == "auto") {
      ASSERT_TRUE(r.converged) << r.stop_reason;
      EXPECT_GE(last.averaged_samples, 3);
      EXPECT_EQ(airloads->averaged_samples, last.averaged_samples);
      EXPECT_NEAR(airloads->noise, 3e-3, 5e-4);  // the scatter of one cycle, as injected
      EXPECT_NEAR(airloads->value, airloads->noise / std::sqrt(last.averaged_samples), 1e-15);
      EXPECT_LE(airloads->value, 2e-3);
      EXPECT_GT(last.rotors[0].airload_residual_relative, 2e-3);  // one cycle: still the noise
      EXPECT_NEAR(final_collective_rad(r), direct_fixed_point_collective(c, 0, 0.00459),
                  0.01 * rad_per_deg);
      const auto history = nlohmann::json::parse(airloads::read_text_file(out / "history.json"));
      EXPECT_EQ(history.at("history").back().at("acceleration").at("averaged_samples").get<int>(),
                last.averaged_samples);
    } else {
      EXPECT_FALSE(r.converged);
      EXPECT_EQ(r.cycles, 15);
      EXPECT_EQ(last.averaged_samples, 0);
    }
    fs::remove_all(out);
  }
}

TEST(CoupledRun, EveryMethodConvergesAndIqnIlsIsNotSlowerThanPlainIteration) {
  std::map<std::string, int> cycles;
  for (const std::string method : {"none", "constant", "aitken", "iqn-ils"}) {
    const fs::path out = scratch(method);
    const CaseRun run = run_case(case_text(method, 30), out);
    EXPECT_TRUE(run.result.converged) << method << ": " << run.result.stop_reason;
    cycles[method] = run.result.cycles;
    std::printf("%s: %d cycles, collective %.6f deg\n", method.c_str(), run.result.cycles,
                final_collective_rad(run.result) / rad_per_deg);
    fs::remove_all(out);
  }
  EXPECT_LE(cycles["iqn-ils"], cycles["none"]);
}

TEST(CoupledRun, TheCycleLimitIsNotConvergence) {
  const fs::path out = scratch("limit");
  const CaseRun run = run_case(case_text("none", 2), out);
  EXPECT_FALSE(run.result.converged);
  EXPECT_EQ(run.result.cycles, 2);
  EXPECT_NE(run.result.stop_reason.find("cycle limit"), std::string::npos)
      << run.result.stop_reason;
  EXPECT_FALSE(run.result.history.back().converged);
  fs::remove_all(out);
}

// Compares two runs cycle by cycle: a resumed run must repeat the uninterrupted one exactly
// (every number of the restart is written with round-trip precision; 1e-12 deg allows nothing
// but round-off in the comparison itself).
void expect_same_run(const coupler::CoupledRunResult& a, const coupler::CoupledRunResult& b) {
  ASSERT_EQ(a.history.size(), b.history.size());
  EXPECT_EQ(a.converged, b.converged);
  for (std::size_t n = 0; n < a.history.size(); ++n)
    for (std::size_t i = 0; i < a.history[n].rotors.size(); ++i) {
      const auto &ra = a.history[n].rotors[i], &rb = b.history[n].rotors[i];
      EXPECT_NEAR(ra.collective_rad / rad_per_deg, rb.collective_rad / rad_per_deg, 1e-12)
          << "cycle " << n;
      EXPECT_NEAR(ra.CT, rb.CT, 1e-15) << "cycle " << n;
      EXPECT_NEAR(ra.airload_residual_relative, rb.airload_residual_relative, 1e-12);
    }
}

TEST(CoupledRun, ResumeAfterAnInterruptionEndsWithTheSameResult) {
  const std::string text = case_text("iqn-ils", 20);
  const fs::path full = scratch("full"), cut = scratch("cut");
  const CaseRun uninterrupted = run_case(text, full);
  ASSERT_TRUE(uninterrupted.result.converged);
  ASSERT_GE(uninterrupted.result.cycles, 4);

  const coupler::Case c = coupler::parse_case(text, case_path);
  {
    // Stopped after two completed cycles (the observer throws, as a signal would end the run).
    MomentumCfd cfd;
    coupler::CoupledRunObserver stop;
    stop.cycle_done = [](const coupler::CycleRecord& r, int) {
      if (r.cycle == 1) throw std::runtime_error("interrupted");
    };
    EXPECT_THROW(coupler::run_coupled(c, cfd, options_for(cut, text), stop), std::runtime_error);
  }
  // A kill between the two renames of the restart leaves only restart.old: resume takes it.
  fs::rename(cut / "restart", cut / "restart.old");
  MomentumCfd fresh;  // a new process: nothing in memory
  const coupler::CoupledRunResult resumed =
      coupler::run_coupled(c, fresh, options_for(cut, text, true));
  EXPECT_TRUE(resumed.resumed);
  EXPECT_EQ(resumed.resumed_at_cycle, 2);
  EXPECT_EQ(fresh.runs(), uninterrupted.result.cycles);  // its counter came back from the restart
  expect_same_run(uninterrupted.result, resumed);
  EXPECT_EQ(final_collective_rad(uninterrupted.result), final_collective_rad(resumed));

  // Resuming a finished run does nothing and reports the same result.
  MomentumCfd idle;
  const coupler::CoupledRunResult again =
      coupler::run_coupled(c, idle, options_for(cut, text, true));
  EXPECT_EQ(idle.runs(), 0);
  expect_same_run(uninterrupted.result, again);
  fs::remove_all(full);
  fs::remove_all(cut);
}

TEST(CoupledRun, ResumeAfterACfdCrashInsideACycleEndsWithTheSameResult) {
  const std::string text = case_text("aitken", 20);
  const fs::path full = scratch("full-aitken"), cut = scratch("crash");
  const CaseRun uninterrupted = run_case(text, full);
  ASSERT_TRUE(uninterrupted.result.converged);
  const coupler::Case c = coupler::parse_case(text, case_path);
  {
    MomentumCfd crashing(3);  // the third CFD run (cycle 2) fails
    EXPECT_THROW(coupler::run_coupled(c, crashing, options_for(cut, text)), adapters::CfdError);
  }
  const auto state = coupler::load_restart(cut, coupler::case_hash(text));
  EXPECT_EQ(state.completed_cycles, 2);
  MomentumCfd fresh;
  expect_same_run(uninterrupted.result,
                  coupler::run_coupled(c, fresh, options_for(cut, text, true)));
  fs::remove_all(full);
  fs::remove_all(cut);
}

TEST(CoupledRun, ResumeWhileAveragingEndsWithTheSameResult) {
  // The window's samples are part of the restart: a run stopped in the averaging phase resumes
  // bit for bit.
  std::string text = case_text("iqn-ils", 15);
  const std::string strict = R"("controls_deg": 1e-5, "airload_relative": 1e-6})";
  text.replace(
      text.find(strict), strict.size(),
      R"("controls_deg": 1e-4, "airload_relative": 2e-3}, "averaging": {"min_samples": 5})");
  const coupler::Case c = coupler::parse_case(text, case_path);
  const fs::path full = scratch("avg-full"), cut = scratch("avg-cut");
  MomentumCfd a;
  a.add_noise(3e-3, false);
  const coupler::CoupledRunResult uninterrupted =
      coupler::run_coupled(c, a, options_for(full, text));
  ASSERT_TRUE(uninterrupted.converged) << uninterrupted.stop_reason;
  const int stop_after = uninterrupted.cycles - 2;
  ASSERT_GT(uninterrupted.history.at(static_cast<std::size_t>(stop_after)).averaged_samples, 1);
  {
    MomentumCfd b;
    b.add_noise(3e-3, false);
    coupler::CoupledRunObserver stop;
    stop.cycle_done = [&](const coupler::CycleRecord& r, int) {
      if (r.cycle == stop_after) throw std::runtime_error("interrupted");
    };
    EXPECT_THROW(coupler::run_coupled(c, b, options_for(cut, text), stop), std::runtime_error);
  }
  MomentumCfd fresh;
  fresh.add_noise(3e-3, false);
  const coupler::CoupledRunResult resumed =
      coupler::run_coupled(c, fresh, options_for(cut, text, true));
  expect_same_run(uninterrupted, resumed);
  EXPECT_EQ(final_collective_rad(uninterrupted), final_collective_rad(resumed));
  fs::remove_all(full);
  fs::remove_all(cut);
}

TEST(CoupledRun, ResumeRefusesAnotherCase) {
  const std::string text = case_text("none", 1);
  const fs::path out = scratch("other");
  run_case(text, out);
  const std::string other = case_text("none", 3);
  const coupler::Case c = coupler::parse_case(other, case_path);
  MomentumCfd cfd;
  try {
    coupler::run_coupled(c, cfd, options_for(out, other, true));
    ADD_FAILURE() << "resumed another case";
  } catch (const coupler::RestartError& e) {
    EXPECT_NE(std::string(e.what()).find("different case"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("state.json"), std::string::npos) << e.what();
  }
  fs::remove_all(out);
  // No restart at all.
  EXPECT_THROW(coupler::run_coupled(c, cfd, options_for(scratch("none"), other, true)),
               coupler::RestartError);
}

TEST(CoupledRun, TwoRotorsMeetTheirOwnTargets) {
  const fs::path out = scratch("two");
  const CaseRun run = run_case(case_text("iqn-ils", 20, "delta-airloads", true), out);
  ASSERT_TRUE(run.result.converged) << run.result.stop_reason;
  ASSERT_EQ(run.result.rotors.size(), 2u);
  // The momentum CFD treats the rotors independently, so each converges to its own fixed point.
  EXPECT_NEAR(final_collective_rad(run.result, 0) / rad_per_deg,
              direct_fixed_point_collective(run.c, 0, 0.00459) / rad_per_deg, 1e-4);
  EXPECT_NEAR(final_collective_rad(run.result, 1) / rad_per_deg,
              direct_fixed_point_collective(run.c, 1, 0.004) / rad_per_deg, 1e-4);
  EXPECT_TRUE(fs::exists(out / "maps" / "second_delta_c.csv"));
  fs::remove_all(out);
}

TEST(CoupledRun, InflowCouplingUsesTheCfdInflow) {
  const fs::path out = scratch("inflow");
  const CaseRun run = run_case(case_text("aitken", 30, "inflow"), out);
  ASSERT_TRUE(run.result.converged) << run.result.stop_reason;
  const coupler::CycleRecord& last = run.result.history.back();
  ASSERT_NE(last.measure("inflow"), nullptr);
  EXPECT_LE(last.measure("inflow")->value, 1e-6);
  // The model's loads with the CFD's inflow meet the target; the CFD's uniform momentum inflow
  // is sqrt(C_T,CFD / 2).
  EXPECT_NEAR(run.result.rotors.at(0).at("CT").get<double>(), 0.00459, 1e-9);
  EXPECT_NEAR(last.rotors[0].cfd_inflow_ratio_mean,
              induced_power_factor * std::sqrt(last.rotors[0].cfd_CT / 2.0), 1e-12);
  fs::remove_all(out);
}

TEST(CoupledRun, PlotsAreRenderedWhenGnuplotIsInstalled) {
  const fs::path out = scratch("plots");
  const std::string text = case_text("iqn-ils", 3);
  const coupler::Case c = coupler::parse_case(text, case_path);
  MomentumCfd cfd;
  coupler::CoupledRunOptions o = options_for(out, text);
  o.run_gnuplot = true;
  std::string notes;
  coupler::CoupledRunObserver observer;
  observer.note = [&](std::string_view m) { notes += std::string(m) + "\n"; };
  const coupler::CoupledRunResult r = coupler::run_coupled(c, cfd, o, observer);
  if (r.plot_images.empty()) {
    // Without gnuplot the run says so and still has the scripts.
    EXPECT_NE(notes.find("gnuplot"), std::string::npos) << notes;
    EXPECT_TRUE(fs::exists(out / "plots" / "convergence.gp"));
  } else {
    EXPECT_TRUE(fs::exists(out / "plots" / "convergence.png")) << notes;
    EXPECT_TRUE(fs::exists(out / "plots" / "disk_main.png")) << notes;
  }
  fs::remove_all(out);
}
