#pragma once
// Actuator-disk flow on the finite-volume solver (DESIGN.md §1.4, docs/fv.md): the second
// built-in CFD of the delta-airload coupler, with the same API shape as solvers/lbm's
// ActuatorDiskFlow so that the memory adapter and `rotorcouple cfd` can use either.
//
// The grid is stretched: uniform cells of R / cells_per_radius over a fine box around the
// rotors' hubs (fine_lo_R .. fine_hi_R), growing by growth_ratio per cell to the far-field box
// (domain_lo_R .. domain_hi_R), all in units of the largest radius R and relative to the hub
// centre. Faces where the wind enters are velocity inlets; all others are far-field pressure
// boundaries (the wake leaves, entrained air arrives at free-stream total pressure); in hover
// every face is far field. Every run() continues from the current field.
//
// Viscosity: nu = U_ref R / reynolds_number with U_ref = |V_inf| + v_h (v_h = sqrt(T/(2 rho A))
// of the most heavily loaded rotor), an effective (numerical) Reynolds number, plus an optional
// Smagorinsky eddy viscosity.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "airloads/actuator_disk.hpp"
#include "airloads/rotor_disk.hpp"
#include "airloads/rotor_geometry.hpp"
#include "solvers/fv/flow_solver.hpp"
#include "solvers/fv/solid_body.hpp"

namespace rotorcouple::fv {

enum class DiskLoadMode {
  uniform_thrust,  // T = RotorDiskState::thrust_N spread uniformly over the annulus, no torque
  airload_map,     // the prescribed map RotorDiskState::total_airloads
  blade_element    // loads from the sampled velocity, the controls/motions and airfoil tables
};
std::string to_string(DiskLoadMode mode);

enum class DomainBoundaries {
  free_air,               // inlets where the wind enters, far field elsewhere
  wind_tunnel_no_slip,    // the four faces parallel to z are no-slip walls
  wind_tunnel_free_slip,  // ... slip walls
};
std::string to_string(DomainBoundaries boundaries);

struct DiskFlowSettings {
  int cells_per_radius = 10;  // fine spacing h = R / cells_per_radius
  // Fine (uniform) box and far-field box, in R, relative to the centre of the rotors' hubs.
  Eigen::Vector3d fine_lo_R{-1.3, -1.3, -1.5};
  Eigen::Vector3d fine_hi_R{1.3, 1.3, 0.4};
  Eigen::Vector3d domain_lo_R{-12.0, -12.0, -15.0};
  Eigen::Vector3d domain_hi_R{12.0, 12.0, 10.0};
  double growth_ratio = 1.15;
  DomainBoundaries boundaries = DomainBoundaries::free_air;
  // How the blade elements at the disk treat the tip and the root (blade-element loads only).
  airloads::DiskTipTreatment tip_treatment;
  // U_ref R / nu. 100: higher values have no stable steady laminar wake on these grids (the
  // residuals stall at 1e-2 from Re 300 up; docs/fv.md "Effective Reynolds number").
  double reynolds_number = 100.0;
  double smagorinsky_constant = 0.0;  // 0: laminar
  ConvectionScheme convection = ConvectionScheme::tvd;
  // SIMPLEC settings (FlowSettings). 0.95 with 6 sweeps: the relaxation is a local pseudo-time
  // step of alpha/(1 - alpha) convective (or diffusive) cell times, and the slow modes of the
  // hover flow are the diffusive ones of the large far-field cells; 0.8 with 2 sweeps needs
  // three times the iterations (docs/fv.md "Convergence").
  double momentum_relaxation = 0.95;
  double pressure_relaxation = 1.0;
  int momentum_sweeps = 6;
  // PCG relative residual per outer iteration. 0.1 (the usual AMG termination of SIMPLE codes):
  // the hover disk reaches the 1e-6 residual drop in the same number of outer iterations as
  // with 1e-2 (227 and 228 at 6 cells/R) with 6.5 instead of 11.6 preconditioned CG iterations
  // each, 20 % less CPU time in all (docs/fv.md "Convergence").
  double pressure_tolerance = 0.1;
  // Gaussian width w of the disk-normal spreading, in h (airloads/actuator_disk.hpp). 1.0, the
  // thinnest layer the staggered grid resolves smoothly (three w-nodes per w): in edgewise
  // flight a spread disk is a stack of thin disks and induces less downwash than one disk
  // (Prandtl's biplane effect), measured at mu = 0.2 and 6 cells/R: 0.74 of Glauert with
  // w = 1 cell (0.17 R), 0.80 with 0.5 cell (docs/fv.md "Forward flight"). The case format's
  // /cfd/fv/kernel_width_cells should default to the same value.
  double kernel_width_cells = 1.0;
  // > 0: the width in metres instead (kernel_width_cells is then ignored), so that the disk
  // source stays the same body of force when the grid is refined (grid studies); it must be at
  // least half a cell across the disk (0.5 h, or 0.5 h_band with a band below).
  double kernel_width_m = 0.0;
  // > 0: the radial ramp of the load at the root and tip in metres; 0: one in-plane cell (h).
  double edge_ramp_m = 0.0;
  // > 0: a refinement band across every disk, cells of R / disk_band_cells_per_radius along the
  // grid axis closest to the disk normal over +-(disk_band_half_width_R R + the disk's extent
  // along that axis from its tilt) about the hub, growing by growth_ratio back to h outside
  // (Axis::stretched with bands). The in-plane spacing stays h. kernel_width_cells then counts
  // band cells: the force layer is thin where the disk is edge-on to the wind, without refining
  // the whole box (docs/fv.md "Forward flight"). 0: no band.
  int disk_band_cells_per_radius = 0;
  double disk_band_half_width_R = 0.2;
  // Solid bodies (a hub sphere, a fuselage box), case frame, metres: the cells whose centres
  // they contain are blocked (solid_body.hpp), with no-slip walls on their faces. Force nodes of
  // a disk that fall on blocked faces are dropped and the rest renormalised, so the applied
  // thrust stays the integrated load. Each body must contain at least one cell centre.
  std::vector<SolidBody> bodies;
  // Where the bodies were given, for the error about a body that blocks no cell (known only
  // once the grid is built): the input file and the location of the array, a JSON pointer such
  // as "/cfd/fv/bodies" (body n is then named ".../n"). Empty file: in-memory settings.
  std::string bodies_file;
  std::string bodies_location = "DiskFlowSettings::bodies";
  // Steady when (a) the largest scaled flow residual is below steady_tolerance and (b) the
  // inflow maps changed by less than disk_steady_tolerance (max |d lambda| / max |lambda|) over
  // the last steady_window iterations (and, in blade-element mode, the loads as well): the disk
  // quantities the coupler uses settle well before the far-field residuals do.
  double steady_tolerance = 1e-3;
  double disk_steady_tolerance = 1e-4;
  int steady_window = 20;
  std::int64_t max_iterations = 2000;  // per run(); reaching it gives converged = false
  int load_update_interval = 5;        // blade-element mode: loads recomputed every ...
  double load_relaxation = 0.5;        // ... with p <- p + a (p_new - p)
  int threads = 0;                     // OpenMP threads, 0: default
  int progress_interval = 20;
};

struct DiskFlowProgress {
  std::int64_t iteration = 0;  // iterations done in this run
  std::int64_t max_iterations = 0;
  double residual = 0.0;  // largest scaled residual
  double steady_tolerance = 0.0;
  double elapsed_s = 0.0;
  std::vector<double> thrust_N;  // per rotor
  std::vector<double> inflow_ratio_mean;
};

struct DiskFlowRun {
  std::vector<airloads::RotorDiskResult> rotors;
  std::int64_t steps = 0;  // outer iterations in this run
  bool converged = false;
  double residual = 0.0;  // largest scaled residual at the end
  double wall_time_s = 0.0;
  double seconds_per_cell_iteration = 0.0;
  std::vector<Residuals> history;  // of this run
  std::string message;             // why it stopped
};

class ActuatorDiskFlow {
 public:
  // rotors: geometry of every rotor; thrust_estimate_N: one per rotor (sets U_ref). Throws
  // FvInputError for bad settings (naming the DiskFlowSettings member) or mismatched sizes.
  ActuatorDiskFlow(const DiskFlowSettings& settings, const airloads::FlowConditions& conditions,
                   const std::vector<airloads::RotorGeometry>& rotors,
                   const std::vector<double>& thrust_estimate_N);
  ~ActuatorDiskFlow();
  ActuatorDiskFlow(const ActuatorDiskFlow&) = delete;
  ActuatorDiskFlow& operator=(const ActuatorDiskFlow&) = delete;

  const DiskFlowSettings& settings() const { return settings_; }
  const FlowSolver& solver() const { return *solver_; }
  const Grid& grid() const { return solver_->grid(); }
  double kinematic_viscosity_m2_s() const { return solver_->settings().kinematic_viscosity_m2_s; }
  double reference_velocity_m_s() const { return reference_velocity_m_s_; }
  // Cell size across the disks (the band's spacing, or h without a band) and the Gaussian width
  // w of the force layer that follows from the settings.
  double disk_normal_spacing_m() const { return disk_normal_spacing_m_; }
  double kernel_width_m() const;
  std::string describe_boundaries() const;

  // Runs to steady state or max_iterations; `rotors` must match the constructor's geometry.
  // Throws DivergenceError (with a hint) if the flow blows up.
  DiskFlowRun run(const std::vector<airloads::RotorDiskState>& rotors, DiskLoadMode mode,
                  const std::function<void(const DiskFlowProgress&)>& progress = {});

  // Air velocity (case frame, m/s) at a case-frame point.
  Eigen::Vector3d velocity_m_s(const Eigen::Vector3d& point_m) const;

  // Restart file (restart_file.hpp) and VTK rectilinear grid (vtk_writer.hpp).
  void save_restart(const std::filesystem::path& path) const;
  void load_restart(const std::filesystem::path& path);
  void write_vtr(const std::filesystem::path& path) const;

 private:
  struct RotorNodes;  // force nodes of one rotor (actuator_disk_flow.cpp)

  DiskFlowSettings settings_;
  airloads::FlowConditions conditions_;
  std::vector<airloads::RotorGeometry> geometry_;
  double reference_velocity_m_s_ = 0.0;
  double disk_normal_spacing_m_ = 0.0;
  std::unique_ptr<FlowSolver> solver_;
  std::vector<RotorNodes> rotor_nodes_;
  std::vector<airloads::DiskLoad> last_loads_;
};

}  // namespace rotorcouple::fv
