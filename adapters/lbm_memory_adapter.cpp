#include "adapters/lbm_memory_adapter.hpp"

#include <chrono>
#include <system_error>

#include "adapters/flow_slice.hpp"
#include "adapters/memory_adapter_setup.hpp"
#include "airloads/input_error.hpp"
#include "solvers/lbm/lbm_error.hpp"

namespace rotorcouple::adapters {
namespace {

constexpr const char* lbm_source = "lbm (memory adapter)";
constexpr SetupFileFormat lbm_setup_file{.format = "rotorcouple lbm adapter state",
                                         .version = 1,
                                         .field_file = LbmMemoryAdapter::field_file_name,
                                         .step_key = "time_step"};

CfdProgress to_cfd_progress(const lbm::DiskFlowProgress& p) {
  CfdProgress out;
  out.step = p.step;
  out.max_steps = p.max_steps;
  out.steady_measure = p.steady_measure;
  out.steady_tolerance = p.steady_tolerance;
  out.elapsed_s = p.elapsed_s;
  out.estimated_time_left_s = p.estimated_time_left_s;
  return out;
}

}  // namespace

LbmMemoryAdapter::LbmMemoryAdapter(LbmAdapterSettings settings) : settings_(std::move(settings)) {}

LbmMemoryAdapter::~LbmMemoryAdapter() = default;

std::string LbmMemoryAdapter::name() const {
  return "lbm (memory)";
}

void LbmMemoryAdapter::build_flow(const CfdRequest& request, const MemoryAdapterSetup& setup) {
  std::vector<airloads::RotorGeometry> geometries;
  for (const airloads::RotorDiskState& r : request.rotors)
    geometries.push_back(r.geometry);
  flow_ = std::make_unique<lbm::ActuatorDiskFlow>(settings_.flow, setup.flow, geometries,
                                                  setup.thrust_estimate_N);
  setup_ = setup;
}

CfdResult LbmMemoryAdapter::run(const CfdRequest& request, const CfdProgressCallback& progress) {
  const auto start = std::chrono::steady_clock::now();
  check_request(request, lbm_source);
  std::string note;

  if (pending_field_) {
    // Resumed run: rebuild the flow exactly as it was when the field was saved.
    check_same_rotors(*setup_, request, pending_field_->parent_path() / setup_file_name);
    const MemoryAdapterSetup saved = *setup_;
    build_flow(request, saved);
    flow_->load_restart(*pending_field_);
    if (!saved.disk_loads.empty()) flow_->set_disk_loads(saved.disk_loads);
    note = "restarted from " + pending_field_->string() + "; ";
    pending_field_.reset();
  }
  if (flow_ && !same_conditions(setup_->flow, request.flow)) {
    note += "free stream changed from " + wind_text(setup_->flow.wind_m_s) + " to " +
            wind_text(request.flow.wind_m_s) + ": flow field rebuilt from rest; ";
    flow_.reset();
  }
  if (!flow_) build_flow(request, setup_for(request));

  lbm::DiskFlowRun run;
  try {
    const auto observer =
        progress ? std::function<void(const lbm::DiskFlowProgress&)>(
                       [&](const lbm::DiskFlowProgress& p) { progress(to_cfd_progress(p)); })
                 : std::function<void(const lbm::DiskFlowProgress&)>();
    // Actuator lines compute their loads from the blade elements whatever the load mode.
    run = settings_.flow.rotor_model == lbm::RotorModel::actuator_line
              ? flow_->run_lines(request.rotors, observer)
              : flow_->run(request.rotors, settings_.load_mode, observer);
  } catch (const lbm::DivergenceError& e) {
    throw CfdError(lbm_source, e.what());
  }

  body_force_N_ = run.body_force_N;
  CfdResult result;
  result.rotors = std::move(run.rotors);
  result.diagnostics.steps = run.steps;
  result.diagnostics.residual = run.steady_measure;
  result.diagnostics.converged = run.converged;
  result.diagnostics.stationary = run.stationary;
  result.diagnostics.message = note + run.message;
  check_result(request, result, lbm_source);
  if (!request.work_dir.empty()) {
    // The slice through the rotor axis for the run's plots, between the first and the last
    // cell centre of the lattice (velocity_m_s interpolates between centres and rejects points
    // outside them); samples fall midway between centres.
    const double dx = flow_->units().dx_m();
    const lbm::GridSize n = flow_->grid_size();
    FlowSliceBox box;
    box.lo_m = flow_->origin_m();
    box.hi_m = box.lo_m + dx * Eigen::Vector3d(n.nx - 1, n.ny - 1, n.nz - 1);
    box.spacing_m = dx;
    std::vector<airloads::RotorGeometry> geometries;
    for (const airloads::RotorDiskState& r : request.rotors)
      geometries.push_back(r.geometry);
    std::filesystem::create_directories(request.work_dir);
    write_flow_slice(
        request.work_dir / flow_slice_file_name,
        [&](const Eigen::Vector3d& p) { return flow_->velocity_m_s(p); }, box, geometries);
  }
  result.diagnostics.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

void LbmMemoryAdapter::save_state(const std::filesystem::path& dir) const {
  if (!flow_)
    throw CfdError(lbm_source, "no flow field to save yet (save_state before the first run)");
  std::filesystem::create_directories(dir);
  // The lattice file is written to a temporary name and renamed by the solver itself
  // (solvers/lbm/restart_file.hpp); the setup file is renamed last, so that a state directory
  // with a new setup file always has the matching field file.
  flow_->save_restart(dir / field_file_name);
  MemoryAdapterSetup setup = *setup_;
  setup.disk_loads = flow_->disk_loads();
  write_setup_file(dir / setup_file_name, lbm_setup_file, setup, flow_->solver().time_step());
}

void LbmMemoryAdapter::restore_state(const std::filesystem::path& dir) {
  const std::filesystem::path setup_path = dir / setup_file_name;
  const std::filesystem::path field_path = dir / field_file_name;
  MemoryAdapterSetup setup = read_setup_file(setup_path, lbm_setup_file);
  std::error_code error;
  if (!std::filesystem::is_regular_file(field_path, error))
    throw InputError(
        field_path.string(), "", "no such file",
        "the lattice restart file written by save_state next to " + setup_path.string());
  flow_.reset();
  setup_ = setup;
  pending_field_ = field_path;
}

void LbmMemoryAdapter::write_vtk(const std::filesystem::path& path) const {
  if (!flow_)
    throw CfdError(lbm_source, "no flow field to write yet (write_vtk before the first run)");
  flow_->write_vti(path);
}

std::optional<std::filesystem::path> LbmMemoryAdapter::write_flow_field(
    const std::filesystem::path& dir) const {
  if (!flow_) return std::nullopt;
  const std::filesystem::path file = dir / "flow.vti";
  write_vtk(file);
  return file;
}

std::string LbmMemoryAdapter::describe() const {
  if (!flow_) return "";
  std::string text = flow_->units().describe();
  if (!text.empty() && text.back() != '\n') text += '\n';
  text += flow_->describe_boundaries();
  if (!text.empty() && text.back() != '\n') text += '\n';
  for (const std::string& w : flow_->units().warnings())
    text += "warning: " + w + "\n";
  return text;
}

}  // namespace rotorcouple::adapters
