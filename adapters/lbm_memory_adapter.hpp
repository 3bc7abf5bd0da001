#pragma once
// The built-in lattice-Boltzmann actuator-disk solver behind the CFD adapter interface, in this
// process (DESIGN.md §1.1, §1.4; issue 6 "memory adapter").
//
// One lbm::ActuatorDiskFlow lives across the coupling cycles: it is created by the first run()
// from that request's rotor geometries and thrusts (the thrusts fix the time step through the
// momentum-theory wake velocity, solvers/lbm/units.hpp), and every later run() continues from the
// field the previous one left, so a cycle only has to follow the change of the loads. The field
// is saved after a completed cycle (save_state) and restored on a resumed run (restore_state);
// the flow is then rebuilt with the setup it was saved with, so the lattice units match the file.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "adapters/cfd_adapter.hpp"
#include "adapters/memory_adapter_setup.hpp"
#include "solvers/lbm/actuator_disk_flow.hpp"

namespace rotorcouple::adapters {

struct LbmAdapterSettings {
  lbm::DiskFlowSettings flow;
  // blade_element in coupled runs (the CFD evaluates its own loads, which is what makes c_CFD
  // differ from c_total); uniform_thrust or airload_map for a CFD run with a prescribed load
  // (`rotorcouple cfd`), where the thrust resp. the map come from the request's rotor states.
  lbm::DiskLoadMode load_mode = lbm::DiskLoadMode::blade_element;
};

class LbmMemoryAdapter final : public CfdAdapter {
 public:
  // Names of the files save_state writes into its directory.
  static constexpr const char* field_file_name = "lbm-field.rclbm";
  static constexpr const char* setup_file_name = "lbm-setup.json";
  // Written by run() into the request's work_dir (if it has one): the flow in a plane through
  // the rotor axis (adapters/flow_slice.hpp), which the run command plots.
  static constexpr const char* flow_slice_file_name = "flow_slice.dat";

  // Settings are checked when the flow is built (first run), where lbm::ActuatorDiskFlow reports
  // a bad value as LbmInputError naming the DiskFlowSettings member.
  explicit LbmMemoryAdapter(LbmAdapterSettings settings);
  ~LbmMemoryAdapter() override;

  std::string name() const override;  // "lbm (memory)"

  // Checks the request (check_request), builds the flow on the first call (or after a change of
  // the free stream, which the lattice's inlet faces cannot follow: the field then restarts from
  // rest and the diagnostics say so), runs it to steady state or the step limit and checks the
  // result (check_result). Bad rotor states: airloads::AirloadsInputError; a geometry that
  // differs from the first cycle's: lbm::LbmInputError; a diverged flow: CfdError.
  CfdResult run(const CfdRequest& request, const CfdProgressCallback& progress) override;

  // Writes dir/lbm-field.rclbm (the lattice) and dir/lbm-setup.json (free stream, atmosphere,
  // rotor names and the thrusts the time step was derived from), each to a temporary name first
  // and then renamed. CfdError if no run has been made yet (there is no field to save).
  void save_state(const std::filesystem::path& dir) const override;
  // Reads dir/lbm-setup.json now (InputError naming the file and key if it is missing or does
  // not fit) and the field when the next run() builds the flow: the lattice file is checked
  // against the rebuilt flow (size, precision, solids, checksums) and rejected with an
  // LbmInputError naming the file.
  void restore_state(const std::filesystem::path& dir) override;

  const LbmAdapterSettings& settings() const { return settings_; }
  // The flow of the last run; nullptr before the first run.
  const lbm::ActuatorDiskFlow* flow() const { return flow_.get(); }
  // Velocity, pressure and vorticity of the current field as VTK image data (.vti), written
  // atomically; CfdError before the first run.
  // dir/flow.vti (write_vtk) after a run; nothing before the first run.
  std::optional<std::filesystem::path> write_flow_field(
      const std::filesystem::path& dir) const override;
  void write_vtk(const std::filesystem::path& path) const;
  // Units (Delta x, Delta t, tau, Reynolds and Mach numbers) and boundary faces of the flow, with
  // its warnings; empty before the first run.
  std::string describe() const;
  // Per solid body of the settings: the force of the air on it [N, case frame] averaged over
  // the last run's steady window (lbm::DiskFlowRun::body_force_N); empty before the first run.
  const std::vector<Eigen::Vector3d>& body_force_N() const { return body_force_N_; }

 private:
  void build_flow(const CfdRequest& request, const MemoryAdapterSetup& setup);

  LbmAdapterSettings settings_;
  std::unique_ptr<lbm::ActuatorDiskFlow> flow_;
  std::optional<MemoryAdapterSetup> setup_;             // of flow_ (or of a pending restore)
  std::optional<std::filesystem::path> pending_field_;  // restore_state: loaded by the next run
  std::vector<Eigen::Vector3d> body_force_N_;           // of the last run
};

}  // namespace rotorcouple::adapters
