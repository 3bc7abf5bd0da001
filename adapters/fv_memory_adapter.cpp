#include "adapters/fv_memory_adapter.hpp"

#include <chrono>
#include <sstream>
#include <system_error>

#include "adapters/memory_adapter_setup.hpp"
#include "airloads/input_error.hpp"
#include "solvers/fv/fv_error.hpp"

namespace rotorcouple::adapters {
namespace {

constexpr const char* fv_source = "fv (memory adapter)";
constexpr SetupFileFormat fv_setup_file{.format = "rotorcouple fv adapter state",
                                        .version = 1,
                                        .field_file = FvMemoryAdapter::field_file_name,
                                        .step_key = "iteration"};

}  // namespace

FvMemoryAdapter::FvMemoryAdapter(FvAdapterSettings settings) : settings_(std::move(settings)) {}

FvMemoryAdapter::~FvMemoryAdapter() = default;

std::string FvMemoryAdapter::name() const {
  return "fv (memory)";
}

void FvMemoryAdapter::build_flow(const CfdRequest& request, const MemoryAdapterSetup& setup) {
  std::vector<airloads::RotorGeometry> geometries;
  for (const airloads::RotorDiskState& r : request.rotors)
    geometries.push_back(r.geometry);
  flow_ = std::make_unique<fv::ActuatorDiskFlow>(settings_.flow, setup.flow, geometries,
                                                 setup.thrust_estimate_N);
  setup_ = setup;
}

CfdResult FvMemoryAdapter::run(const CfdRequest& request, const CfdProgressCallback& progress) {
  const auto start = std::chrono::steady_clock::now();
  check_request(request, fv_source);
  std::string note;
  if (pending_field_) {
    check_same_rotors(*setup_, request, pending_field_->parent_path() / setup_file_name);
    const MemoryAdapterSetup saved = *setup_;
    build_flow(request, saved);
    flow_->load_restart(*pending_field_);
    note = "restarted from " + pending_field_->string() + "; ";
    pending_field_.reset();
  }
  if (flow_ && !same_conditions(setup_->flow, request.flow)) {
    note += "free stream changed from " + wind_text(setup_->flow.wind_m_s) + " to " +
            wind_text(request.flow.wind_m_s) + ": flow field rebuilt; ";
    flow_.reset();
  }
  if (!flow_) build_flow(request, setup_for(request));
  fv::DiskFlowRun run;
  try {
    run = flow_->run(request.rotors, settings_.load_mode,
                     progress ? std::function<void(const fv::DiskFlowProgress&)>(
                                    [&](const fv::DiskFlowProgress& p) {
                                      CfdProgress out;
                                      out.step = p.iteration;
                                      out.max_steps = p.max_iterations;
                                      out.steady_measure = p.residual;
                                      out.steady_tolerance = p.steady_tolerance;
                                      out.elapsed_s = p.elapsed_s;
                                      progress(out);
                                    })
                              : std::function<void(const fv::DiskFlowProgress&)>());
  } catch (const fv::DivergenceError& e) {
    throw CfdError(fv_source, e.what());
  }
  CfdResult result;
  result.rotors = std::move(run.rotors);
  // The FV solver is steady: its result has no sampling error, so the standard error is zero
  // (the iteration error is what the residual tolerance bounds, reported as the residual).
  for (airloads::RotorDiskResult& r : result.rotors) {
    airloads::TimeAverageError zero;
    zero.airloads = airloads::AirloadMap::zeros(r.airloads.grid);
    zero.samples = 1.0;
    r.standard_error = std::move(zero);
  }
  result.diagnostics.steps = run.steps;
  result.diagnostics.residual = run.residual;
  result.diagnostics.converged = run.converged;
  result.diagnostics.message = note + run.message;
  check_result(request, result, fv_source);
  result.diagnostics.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

void FvMemoryAdapter::save_state(const std::filesystem::path& dir) const {
  if (!flow_)
    throw CfdError(fv_source, "no flow field to save yet (save_state before the first run)");
  std::filesystem::create_directories(dir);
  flow_->save_restart(dir / field_file_name);  // written to a temporary name and renamed
  // Renamed last: a state directory with a new setup file always has the matching field file.
  write_setup_file(dir / setup_file_name, fv_setup_file, *setup_, flow_->solver().iterations());
}

void FvMemoryAdapter::restore_state(const std::filesystem::path& dir) {
  const std::filesystem::path setup_path = dir / setup_file_name;
  const std::filesystem::path field_path = dir / field_file_name;
  MemoryAdapterSetup setup = read_setup_file(setup_path, fv_setup_file);
  std::error_code error;
  if (!std::filesystem::is_regular_file(field_path, error))
    throw InputError(
        field_path.string(), "", "no such file",
        "the finite-volume restart file written by save_state next to " + setup_path.string());
  flow_.reset();
  setup_ = setup;
  pending_field_ = field_path;
}

void FvMemoryAdapter::write_vtk(const std::filesystem::path& path) const {
  if (!flow_)
    throw CfdError(fv_source, "no flow field to write yet (write_vtk before the first run)");
  flow_->write_vtr(path);
}

std::optional<std::filesystem::path> FvMemoryAdapter::write_flow_field(
    const std::filesystem::path& dir) const {
  if (!flow_) return std::nullopt;
  const std::filesystem::path file = dir / "flow.vtr";
  write_vtk(file);
  return file;
}

std::string FvMemoryAdapter::describe() const {
  if (!flow_) return "";
  std::ostringstream out;
  out.precision(4);
  out << "grid: " << flow_->grid().describe() << "\n"
      << "viscosity: " << flow_->kinematic_viscosity_m2_s()
      << " m^2/s (Re = " << flow_->settings().reynolds_number
      << " on U_ref = " << flow_->reference_velocity_m_s() << " m/s and R)\n"
      << flow_->describe_boundaries();
  return out.str();
}

}  // namespace rotorcouple::adapters
