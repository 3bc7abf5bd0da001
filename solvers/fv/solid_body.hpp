#pragma once
// Simple solid bodies for the finite-volume solver's blocked cells (FlowSolver's SolidMask): a
// sphere for a hub, an axis-aligned box or ellipsoid for a fuselage or a tunnel insert (issue 7). A
// cell is blocked when its centre lies inside a body (staircase approximation); the no-slip wall
// then sits on the faces of the blocked cells (FlowSolver), so the body is represented to within
// half a cell.

#include <Eigen/Core>
#include <string>
#include <variant>
#include <vector>

#include "solvers/fv/flow_solver.hpp"
#include "solvers/fv/grid.hpp"

namespace rotorcouple::fv {

struct SolidSphere {
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
};

// Axis-aligned box [lower, upper] in the grid's (case) frame.
struct SolidBox {
  Eigen::Vector3d lower_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d upper_m = Eigen::Vector3d::Zero();
};

// Axis-aligned ellipsoid with semi-axes (a, b, c) along x, y, z.
struct SolidEllipsoid {
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d semi_axes_m = Eigen::Vector3d::Zero();
};

using SolidBody = std::variant<SolidSphere, SolidBox, SolidEllipsoid>;

bool contains(const SolidBody& body, const Eigen::Vector3d& point_m);
// "sphere at (0, 0, 0) m, radius 0.15 m" / "box (-1, -0.2, -0.6) .. (1, 0.2, -0.25) m".
std::string describe(const SolidBody& body);

// The blocked cells of `bodies` on `grid` (x fastest; empty when there are no bodies). Throws
// FvInputError naming `file` and body n for a body with a non-positive size, or one that blocks
// no cell (smaller than the grid resolves, or outside the domain). Body n is `location`/n when
// `location` is a JSON pointer (starts with '/', e.g. "/cfd/fv/bodies/1"), `location`[n]
// otherwise ("bodies[1]").
SolidMask solid_mask(const Grid& grid, const std::vector<SolidBody>& bodies,
                     const std::string& location = "bodies", const std::string& file = "");

}  // namespace rotorcouple::fv
