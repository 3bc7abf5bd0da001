#pragma once
// A plane of the CFD's flow field through the rotor axis, as gnuplot grid data: what the run
// command plots as flow_slice.png (coupler/plots.hpp). Velocity magnitude and the axial
// component show the slipstream contraction and the wake a user checks first; the full field
// is in the VTK output for ParaView.
//
// The plane contains rotor 0's hub and its shaft (the vehicle x-z plane y = y_hub, which holds
// the shaft of every rotor tilted forward only); with several rotors whose hubs differ in y but
// share x (side by side) it is the y-z plane x = x_hub through all of them instead.
//
// File format: comment lines starting with '#', then gnuplot grid blocks separated by blank
// lines, one block per value of the horizontal in-plane coordinate, one line per point:
//   a_m  z_m  speed_m_s  w_m_s
// with a the in-plane horizontal coordinate (x or y of the case frame, m), z up (m), the speed
// |u| and the vertical velocity w (positive up; the downwash of a hovering rotor is negative).

#include <Eigen/Core>
#include <filesystem>
#include <functional>
#include <vector>

#include "airloads/rotor_geometry.hpp"

namespace rotorcouple::adapters {

struct FlowSliceBox {
  Eigen::Vector3d lo_m = Eigen::Vector3d::Zero();  // corners of the sampled box (case frame)
  Eigen::Vector3d hi_m = Eigen::Vector3d::Zero();
  double spacing_m = 0.0;  // between samples, > 0 (the CFD's cell size)
};

using VelocityAt = std::function<Eigen::Vector3d(const Eigen::Vector3d& point_m)>;

// Samples `velocity` on the plane chosen as above and writes `file` atomically. At most
// 400 x 400 samples: a coarser spacing is used for larger boxes. std::invalid_argument for an
// empty rotor list, a box with lo >= hi or a spacing <= 0.
void write_flow_slice(const std::filesystem::path& file, const VelocityAt& velocity,
                      const FlowSliceBox& box, const std::vector<airloads::RotorGeometry>& rotors);

}  // namespace rotorcouple::adapters
