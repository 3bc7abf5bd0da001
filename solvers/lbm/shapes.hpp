#pragma once
// Simple solid shapes for bounce-back obstacles: a sphere for a hub, a box or an ellipsoid for
// a fuselage or a tunnel insert. Coordinates are lattice coordinates (cell centre of (i, j, k) at
// (i, j, k)); a cell is solid when its centre lies inside the shape (staircase approximation).

#include <string>
#include <variant>

#include "solvers/lbm/grid.hpp"

namespace rotorcouple::lbm {

struct Sphere {
  Vec3 centre{};
  double radius = 0.0;
};

// Axis-aligned box [lower, upper] (inclusive).
struct Box {
  Vec3 lower{};
  Vec3 upper{};
};

// Axis-aligned ellipsoid with semi-axes (a, b, c).
struct Ellipsoid {
  Vec3 centre{};
  Vec3 semi_axes{};
};

using Shape = std::variant<Sphere, Box, Ellipsoid>;

// No-slip wall model of a solid. Half-way bounce-back puts the wall half-way between fluid and
// solid cell centres (the staircase of the solid cells); interpolated bounce-back (Bouzidi,
// Firdaouss & Lallemand 2001; boundary.hpp) puts it on the shape's surface, which a curved body
// a few cells across needs (a sphere of radius 5 cells: drag 17 % high with the staircase).
enum class SolidWall { HalfwayBounceBack, InterpolatedBounceBack };

bool contains(const Shape& shape, const Vec3& point);

// True when the shape has a volume: radius > 0, upper > lower along every axis, semi-axes > 0.
bool has_volume(const Shape& shape);

// The shape seen from a frame whose origin is at `origin` and whose unit length is `spacing` in
// the shape's units: lattice coordinates of a shape given in metres (origin: the case-frame
// position of cell (0, 0, 0)'s centre, spacing: Delta x).
Shape rescaled(const Shape& shape, const Vec3& origin, double spacing);

// "sphere at (x, y, z) m, radius r m" and the like, for messages; `unit` follows each length.
std::string describe(const Shape& shape, const std::string& unit);

}  // namespace rotorcouple::lbm
