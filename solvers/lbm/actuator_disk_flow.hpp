#pragma once
// Actuator-disk flow on the D3Q19 lattice-Boltzmann solver, in physical units (DESIGN.md §1.4,
// docs/lbm.md "Actuator disk"): the built-in CFD of the delta-airload coupler.
//
// The case frame (x aft, y starboard, z up) is the lattice frame; a box of domain_R x R (R the
// largest rotor radius) is placed around the rotors' hubs (rotor_position_fraction). Faces are
// chosen from the wind direction (velocity inlets where the air comes in, zero-gradient outflows
// with sponge layers where it leaves; in hover all faces are open with sponges toward rest).
// Every run() continues from the current field (the coupler calls it once per cycle), resets
// the steady-state detector and returns time-averaged disk quantities on each rotor's exchange
// grid.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "airloads/actuator_disk.hpp"
#include "airloads/rotor_disk.hpp"
#include "airloads/rotor_geometry.hpp"
#include "solvers/lbm/actuator_line.hpp"
#include "solvers/lbm/refinement.hpp"
#include "solvers/lbm/shapes.hpp"
#include "solvers/lbm/solver.hpp"
#include "solvers/lbm/steady_state.hpp"
#include "solvers/lbm/time_average_error.hpp"
#include "solvers/lbm/units.hpp"

namespace rotorcouple::lbm {

enum class DiskLoadMode {
  uniform_thrust,  // T = RotorDiskState::thrust_N spread uniformly over the annulus, no torque
  airload_map,     // the prescribed map RotorDiskState::total_airloads
  blade_element    // loads from the sampled velocity, the controls/motions and airfoil tables
};
std::string to_string(DiskLoadMode mode);

enum class DomainBoundaries {
  free_air,               // inlet/outflow from the wind direction; all other faces open
  wind_tunnel_no_slip,    // faces parallel to the main wind axis (z in hover) are no-slip walls
  wind_tunnel_free_slip,  // ... free-slip walls
};
std::string to_string(DomainBoundaries boundaries);

// Initial field of a fresh run (step 0) in hover, i.e. with a wind below 10 % of the rotors'
// momentum-theory induced velocity v_h. In wind the field always starts as the uniform stream.
enum class InitialFlow {
  rest,       // air at rest, loads ramped up over startup_ramp_steps
  slipstream  // every rotor's momentum-theory slipstream, loads at full strength at once
};
std::string to_string(InitialFlow initial);

// A solid body in an actuator-disk flow (a hub sphere, a fuselage box or ellipsoid): a shape of
// shapes.hpp whose coordinates and lengths are in metres in the case frame, and its wall model.
struct DiskFlowBody {
  Shape shape_m;
  SolidWall wall = SolidWall::HalfwayBounceBack;
};

// Local grid refinement around the rotors (refinement.hpp, docs/lbm.md "Grid refinement"):
// `levels` nested boxes, each halving the cell size (cells_per_radius is that of level 0). The
// finest box spans region_R x R (x, y, z of the case) around the hubs (the bounding box of all
// hubs, grown by region_R / 2 on every side); each coarser refined box is the next finer one
// grown by 4 of its own cells on every side. The disks are spread on and sampled from the
// finest level. levels = 0: the uniform lattice.
struct DiskFlowRefinement {
  int levels = 0;
  Eigen::Vector3d region_R{2.5, 2.5, 1.5};
  // Where the refinement was given, for the errors that need the lattice (a region that does
  // not fit the box or does not hold a disk): the input file and a JSON pointer such as
  // "/cfd/lbm/refinement". Empty file: in-memory settings.
  std::string file;
  std::string location = "DiskFlowSettings.refinement";
  std::string key(const std::string& member) const {
    return location + (location.starts_with('/') ? "/" : ".") + member;
  }
};

// How the rotors act on the air (docs/actuator-lines.md).
enum class RotorModel {
  disk,          // the time-averaged actuator disk: a steady run per cycle
  actuator_line  // one moving line per blade, loads from the blade elements every step; a run
                 // marches revolutions until the phase-averaged loads repeat
};
std::string to_string(RotorModel model);

// The actuator lines (rotor_model = actuator_line, run_lines()). The blade elements sit at the
// exchange grid's stations; their loads come from the airfoil tables in the sampled velocity.
struct ActuatorLineSettings {
  ProjectionKernel kernel;  // widths in cells
  SamplingOptions sampling;
  // The rotor's tip-loss factor on the lift (its /tip_loss model, e.g. the papers' tanh, 000 eqs
  // 12-13); false: none.
  bool tip_loss = true;
  // The filtered lifting-line correction of the kernel's smoothing (filtered_lifting_line.hpp):
  // the velocity at each element gets u_opt - u_les of its blade's trailed vorticity, with the
  // optimal core optimal_width_chords x chord and the lattice core of the kernel (ε, or
  // sqrt(ε_c ε_t) for the anisotropic kernel). Computed from the previous step's circulation and
  // relaxed, each step taking correction_relaxation of the new value (as in AMR-Wind's FLLC).
  bool filtered_lifting_line = true;
  double optimal_width_chords = 0.25;
  double correction_relaxation = 0.1;
  // The time step keeps the fastest blade point (tip speed + wind) below this many cells per
  // step: the lattice velocity scale is lowered below max_lattice_velocity when the flow speeds
  // alone would let the tip jump further (docs/actuator-lines.md "Time step").
  double tip_cells_per_step = 0.5;
  // The speed that limit applies to [m/s]: the largest tip speed plus the wind, given by the
  // setup (the flow needs it before it sees a rotor state). > 0.
  double blade_speed_m_s = 0.0;
  int max_revolutions = 20;  // per run()
  // c_CFD is the phase average over the last average_revolutions revolutions; the run is
  // periodic when that average's thrust and c_CFD map change less than periodic_tolerance from
  // the average over the average_revolutions before.
  int average_revolutions = 1;
  double periodic_tolerance = 2e-3;
};

struct DiskFlowSettings {
  RotorModel rotor_model = RotorModel::disk;
  ActuatorLineSettings line;
  int cells_per_radius = 16;                 // Delta x = R / cells_per_radius (level 0)
  Eigen::Vector3d domain_R{6.0, 6.0, 10.0};  // box edges in units of R (x, y, z of the case)
  // Where the centre of the rotors' hubs sits in the box, as a fraction of each edge from the
  // x/y/z-min face. Unset: 0.5 - 0.1 w_hat (upstream of the centre against the wind direction
  // w_hat) and, in z, 0.1 higher, so that a hover disk sits 40 % of the height from the top.
  std::optional<Eigen::Vector3d> rotor_position_fraction;
  DomainBoundaries boundaries = DomainBoundaries::free_air;
  // Solid bodies: the cells whose centres a body contains become bounce-back solids
  // (Solver::add_solid), added in this order. Disk force cells inside a body are dropped and the
  // rest renormalised, so the fluid still receives the whole integrated load; disk sampling
  // points inside a body see the air at rest. Each body must contain at least one cell centre
  // that no earlier body holds.
  std::vector<DiskFlowBody> bodies;
  // Where the bodies were given, for the error about a body that holds no cell (known only once
  // the lattice exists): the input file and the location of the array, a JSON pointer such as
  // "/cfd/lbm/bodies" (body n is then ".../n"). Empty file: in-memory settings.
  std::string bodies_file;
  std::string bodies_location = "DiskFlowSettings::bodies";
  // How the blade elements at the disk treat the tip and the root (blade-element loads only).
  airloads::DiskTipTreatment tip_treatment;
  double max_lattice_velocity = 0.1;  // |V_inf| + 2 v_h maps to this (units.hpp)
  // tau of level 0; lattice viscosity (tau - 1/2)/3. With refinement level l has
  // 1/2 + 2^l (tau - 1/2): the same physical viscosity on every level (refinement.hpp).
  double relaxation_time = 0.505;
  // > 0: the effective Reynolds number V_ref R / nu_eff (V_ref = |V_inf| + v_h, as the FV's)
  // sets the relaxation time instead, so that the physical viscosity stays the same when the
  // lattice is refined: tau = 1/2 + 3 (V_ref / u_ref) cells_per_radius u_lat / Re (units.hpp).
  double reynolds_number = 0.0;
  double smagorinsky_constant = 0.1;
  Precision precision = Precision::Double;
  // Gaussian width w of the disk-normal spreading. The spread disk is a stack of thin disks,
  // and in edgewise flight a stack induces less downwash than one disk (Prandtl's biplane
  // effect): at 16 cells per radius the mean inflow at mu = 0.3 fell 10 % below Glauert with
  // w = 1.5 and 5 % with w = 0.75 (docs/lbm.md "Forward flight"), so the default is 0.75.
  double kernel_width_cells = 0.75;
  // > 0: the width in metres instead (kernel_width_cells is then ignored), so that the spread
  // disk stays the same body of force when the lattice is refined (grid studies); at least half
  // a cell of the finest level.
  double kernel_width_m = 0.0;
  // > 0: the radial ramp of the load at the root and tip in metres; 0: one cell of the level the
  // disk is spread on.
  double edge_ramp_m = 0.0;
  int sponge_cells = 0;  // 0: auto, max(16, cells_per_radius / 2) (SpongeLayer defaults)
  double sponge_strength = 0.2;
  double steady_tolerance = 1e-4;  // std / |mean| of every disk quantity over the window
  int steady_window_steps = 0;     // 0: auto, the time the air at u_ref needs for 2 R
  int sample_interval_steps = 10;  // disk quantities sampled (and averaged) every this many
  // Per run(). Reaching it gives converged = false unless the flow is statistically stationary
  // (no drift beyond the statistical error over the averaging record): then the run returns the
  // time average of that record with its standard error, converged and marked stationary.
  std::int64_t max_steps = 100000;
  // A flow that is not steady after this many windows (an unsteady wake whose scatter stays
  // above the tolerance) stops as soon as it is stationary and the standard error of the mean of
  // every disk quantity is below steady_tolerance x |mean|: its time average is then known to
  // the tolerance (docs/lbm.md "Statistical error of the time average").
  int stationary_min_windows = 4;
  // Weights of M^2 c_n, M^2 c_c, M^2 c_m in the trace autocovariance of the c_CFD map whose
  // autocorrelation time sets the map's standard error: those of the coupler's airload norm
  // (coupler::coupling_airload_weights), so that the error estimate is the one its norm needs.
  Eigen::Vector3d error_field_weights{1.0, 20.0, 25.0};
  int load_update_interval_steps = 10;  // blade-element mode: loads recomputed every ...
  double load_relaxation = 0.3;         // ... with under-relaxation p <- p + a (p_new - p)
  // Loads ramp up linearly over this many steps when a run starts from a fresh field (step 0)
  // to avoid an impulsive start; < 0: auto (one window).
  int startup_ramp_steps = -1;
  // Starting from the slipstream skips the ramp and the starting vortex a disk spun up from rest
  // sheds. Not the default: at 16 cells per radius the uniform hover disk was "steady" (1e-3)
  // after 1820 instead of 2360 steps, but while the field still relaxed from the idealised tube,
  // with the mean inflow 4.6 % above momentum theory instead of 0.6 % below (docs/lbm.md).
  InitialFlow initial_flow = InitialFlow::rest;
  int threads = 0;  // OpenMP threads, 0: default
  int progress_interval_steps = 200;
  DiskFlowRefinement refinement;  // no bodies with levels > 0 (not supported yet)
};

// One blade element of an actuator line whose motion and loads come from outside the flow (the
// comprehensive model in a tight coupling: coupler/tight_coupling.hpp), case frame.
struct LineElement {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();       // the force point (quarter chord)
  Eigen::Vector3d chord_axis = Eigen::Vector3d::UnitX();      // unit, leading to trailing edge
  Eigen::Vector3d thickness_axis = Eigen::Vector3d::UnitZ();  // unit, span x chord
  Eigen::Vector3d span_axis = Eigen::Vector3d::UnitY();       // unit, root to tip
  double span_width_m = 0.0;  // the element's extent along the span, > 0
  double chord_m = 0.0;       // > 0
};

struct DiskFlowProgress {
  std::int64_t step = 0;        // steps done in this run
  std::int64_t max_steps = 0;   // the run's limit
  double steady_measure = 0.0;  // +inf until the first window is full
  double steady_tolerance = 0.0;
  double elapsed_s = 0.0;
  double mlups = 0.0;
  // Estimated steps and wall time until steady: the decay of the steady-state measure
  // extrapolated to the tolerance (ConvergenceEstimate), capped by max_steps; NaN while no
  // estimate exists (window filling, measure not decreasing).
  double estimated_steps_left = std::numeric_limits<double>::quiet_NaN();
  double estimated_time_left_s = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> thrust_N;  // per rotor, latest sample
  std::vector<double> inflow_ratio_mean;
};

struct DiskFlowRun {
  // Time-averaged over the last window (steady) or over the stationary record (stationary),
  // each with its standard error (RotorDiskResult::standard_error).
  std::vector<airloads::RotorDiskResult> rotors;
  std::int64_t steps = 0;  // taken in this run
  // A valid time average: steady (the window's scatter and drift below the tolerance) or
  // statistically stationary (stationary = true: unsteady, but no drift beyond the statistical
  // error; the standard errors say how well the mean is known).
  bool converged = false;
  bool stationary = false;
  std::int64_t averaging_steps = 0;  // length of the record the results average
  double steady_measure = 0.0;
  double wall_time_s = 0.0;
  double mlups = 0.0;   // lattice cell updates per second over the run, in millions
  std::string message;  // why it stopped
  // Per body (DiskFlowSettings::bodies): the force of the air on it [N], case frame, by momentum
  // exchange (Ladd 1994) and averaged over the same window as the disk quantities; in hover its
  // -z component is the body's download.
  std::vector<Eigen::Vector3d> body_force_N;
};

class ActuatorDiskFlow {
 public:
  // rotors: the geometry of every rotor (positions, tilts, radius); thrust_estimate_N: one per
  // rotor, used for the time step (v_h of the most heavily loaded disk). Throws LbmInputError
  // for bad settings (naming the DiskFlowSettings member) or mismatched sizes.
  ActuatorDiskFlow(const DiskFlowSettings& settings, const airloads::FlowConditions& conditions,
                   const std::vector<airloads::RotorGeometry>& rotors,
                   const std::vector<double>& thrust_estimate_N);
  ~ActuatorDiskFlow();
  ActuatorDiskFlow(const ActuatorDiskFlow&) = delete;
  ActuatorDiskFlow& operator=(const ActuatorDiskFlow&) = delete;

  const UnitConversion& units() const { return units_; }
  const DiskFlowSettings& settings() const { return settings_; }
  const Solver& solver() const { return lattice_->level(0); }  // level 0
  const RefinedLattice& lattice() const { return *lattice_; }
  // Case-frame position of lattice cell (0, 0, 0)'s centre, and the lattice size.
  const Eigen::Vector3d& origin_m() const { return origin_m_; }
  GridSize grid_size() const { return solver().grid().size(); }  // level 0
  Eigen::Vector3d lattice_coordinates(const Eigen::Vector3d& point_m) const;
  // Face types and sponges chosen for the flight condition, one line per face, then one line
  // per solid body.
  std::string describe_boundaries() const;
  // Number of lattice cells that carry disk force (after the last run or set_loads).
  std::size_t forced_cells() const;

  // Runs to steady state or max_steps. `rotors` must match the constructor's geometry (same
  // count, radius, position, tilts; LbmInputError otherwise) and pass airloads::validate.
  // Throws DivergenceError (with the usual hint) if the flow blows up.
  DiskFlowRun run(const std::vector<airloads::RotorDiskState>& rotors, DiskLoadMode mode,
                  const std::function<void(const DiskFlowProgress&)>& progress = {});

  // rotor_model = actuator_line: marches the flow with one actuator line per blade, each step
  // placing the blade elements (the exchange grid's stations) from the rotor state's azimuth,
  // pitch and flap, sampling the air there, evaluating their loads and projecting them, until
  // the thrust and c_CFD map averaged over line.average_revolutions revolutions change less than
  // line.periodic_tolerance from the average before (converged) or line.max_revolutions /
  // max_steps is reached.
  // Returns c_CFD and the inflow phase-averaged on the exchange grid over the last
  // line.average_revolutions revolutions. The blades' azimuth follows the lattice's time step,
  // so a run continued from a restart file continues the same motion.
  DiskFlowRun run_lines(const std::vector<airloads::RotorDiskState>& rotors,
                        const std::function<void(const DiskFlowProgress&)>& progress = {});

  // ---- actuator lines driven from outside (tight coupling) -----------------------------------
  // Needs rotor_model = actuator_line (its kernel and sampling are used; LbmInputError
  // otherwise). One exchange per lattice step:
  //   sample_line_elements(elements) — the air at each element (case frame, m/s) with the
  //     line's sampling, its projection stencil built and kept for the step;
  //   step_line_elements(forces) — each element's force of the air on the blade [N, case frame]
  //     given to the fluid with the opposite sign through that stencil (exactly, to rounding),
  //     then one lattice step.
  // Elements as LineElement; LbmInputError for a bad element (actuator_line.hpp) or a force
  // count that differs from the last sample's element count.
  std::vector<Eigen::Vector3d> sample_line_elements(std::span<const LineElement> elements);
  void step_line_elements(std::span<const Eigen::Vector3d> force_on_blade_N);
  // The forces of step_line_elements set in the lattice without stepping: a restarted run sets
  // the forces of the step before its restart point again (the lattice file does not hold them,
  // and the sampled velocity includes half of the force of the last step, Guo et al. 2002).
  void set_line_element_forces(std::span<const Eigen::Vector3d> force_on_blade_N);
  double time_step_s() const { return units_.dt_s(); }
  std::int64_t time_step() const;  // lattice steps since the field started (level 0)
  // DivergenceError (with the usual hint) if the field is not finite.
  void check_divergence() const;

  // Air velocity (case frame, m/s) at a case-frame point, trilinear between cell centres.
  Eigen::Vector3d velocity_m_s(const Eigen::Vector3d& point_m) const;

  // Restart files of the lattice (solver.hpp). The disk loads are not in them: a blade-element
  // run starts from the loads the previous run ended with (disk_loads), which an adapter saves
  // beside the lattice file and gives back with set_disk_loads, so that a resumed run continues
  // exactly where an uninterrupted one would.
  void save_restart(const std::filesystem::path& path) const;
  void load_restart(const std::filesystem::path& path);
  const std::vector<airloads::DiskLoad>& disk_loads() const { return last_loads_; }
  // One load per rotor (an entry with an empty grid: none known); AirloadsInputError otherwise.
  void set_disk_loads(std::vector<airloads::DiskLoad> loads);
  // Velocity [m/s], pressure [Pa] relative to ambient, vorticity [1/s] in case-frame metres.
  // With refinement, level l >= 1 goes to its own file (level_vti_path) on its own spacing;
  // the level-0 file shows the cell averages of the finer levels where they cover it.
  void write_vti(const std::filesystem::path& path) const;
  static std::filesystem::path level_vti_path(const std::filesystem::path& path, int level);

 private:
  struct RotorCells;  // disk cells of one rotor (actuator_disk_flow.cpp)
  // LbmInputError unless there is one state per rotor of the construction, each valid and with
  // the geometry the flow was built with.
  void check_rotor_states(const std::vector<airloads::RotorDiskState>& rotors,
                          const std::string& caller) const;
  // Turns settings_.bodies into solids of the lattice (LbmInputError naming a body that holds
  // no cell).
  void add_bodies();
  // Cells (inclusive range) of level `level` that a rotor's spread disk can reach, and the
  // finest level whose box holds them all (LbmInputError if a finer level covers only part).
  std::array<CellIndex, 2> disk_cell_range(const airloads::HubFrame& frame,
                                           const airloads::RotorDiskState& st, int level) const;
  int disk_level(const airloads::HubFrame& frame, const airloads::RotorDiskState& st,
                 const std::string& where) const;
  // Fresh field: the momentum-theory slipstream of every rotor (v_h per rotor).
  void initialize_slipstream(const std::vector<airloads::RotorDiskState>& rotors,
                             const std::vector<double>& v_h);

  DiskFlowSettings settings_;
  airloads::FlowConditions conditions_;
  std::vector<airloads::RotorGeometry> geometry_;
  UnitConversion units_;
  Eigen::Vector3d origin_m_ = Eigen::Vector3d::Zero();
  std::unique_ptr<RefinedLattice> lattice_;  // one level without refinement
  std::vector<RotorCells> rotor_cells_;
  std::vector<airloads::DiskLoad> last_loads_;  // per rotor, from the previous run (may be empty)
  std::vector<int> body_ids_;                   // solver object id of each body
  // The elements and stencil of the last sample_line_elements.
  std::vector<ActuatorPoint> line_points_;
  KernelStencil line_stencil_;
};

}  // namespace rotorcouple::lbm
