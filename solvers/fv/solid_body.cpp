#include "solvers/fv/solid_body.hpp"

#include <cstddef>
#include <sstream>

#include "solvers/fv/fv_error.hpp"

namespace rotorcouple::fv {

namespace {

std::string vector_text(const Eigen::Vector3d& v) {
  return "(" + number_for_message(v(0)) + ", " + number_for_message(v(1)) + ", " +
         number_for_message(v(2)) + ")";
}

// Variant visitation by overloaded lambdas (the C++17 idiom of cppreference, std::visit).
template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

}  // namespace

bool contains(const SolidBody& body, const Eigen::Vector3d& point_m) {
  return std::visit(
      Overloaded{[&](const SolidSphere& s) {
                   return (point_m - s.centre_m).squaredNorm() <= s.radius_m * s.radius_m;
                 },
                 [&](const SolidBox& b) {
                   return (point_m.array() >= b.lower_m.array()).all() &&
                          (point_m.array() <= b.upper_m.array()).all();
                 },
                 [&](const SolidEllipsoid& e) {
                   return ((point_m - e.centre_m).array() / e.semi_axes_m.array()).square().sum() <=
                          1.0;
                 }},
      body);
}

std::string describe(const SolidBody& body) {
  return std::visit(Overloaded{[](const SolidSphere& s) {
                                 return "sphere at " + vector_text(s.centre_m) + " m, radius " +
                                        number_for_message(s.radius_m) + " m";
                               },
                               [](const SolidBox& b) {
                                 return "box " + vector_text(b.lower_m) + " .. " +
                                        vector_text(b.upper_m) + " m";
                               },
                               [](const SolidEllipsoid& e) {
                                 return "ellipsoid at " + vector_text(e.centre_m) +
                                        " m, semi-axes " + vector_text(e.semi_axes_m) + " m";
                               }},
                    body);
}

SolidMask solid_mask(const Grid& grid, const std::vector<SolidBody>& bodies,
                     const std::string& location, const std::string& file) {
  if (bodies.empty()) {
    return {};
  }
  SolidMask mask(grid.cells(), 0);
  for (std::size_t n = 0; n < bodies.size(); ++n) {
    const SolidBody& body = bodies[n];
    const std::string index = std::to_string(n);
    const std::string where =
        location.starts_with('/') ? location + "/" + index : location + "[" + index + "]";
    const bool sized = std::visit(
        Overloaded{[](const SolidSphere& s) { return s.radius_m > 0.0; },
                   [](const SolidBox& b) { return (b.upper_m.array() > b.lower_m.array()).all(); },
                   [](const SolidEllipsoid& e) { return (e.semi_axes_m.array() > 0.0).all(); }},
        body);
    if (!sized) {
      throw FvInputError(
          file, where, describe(body),
          "a sphere with radius > 0, a box with upper > lower along every axis or an "
          "ellipsoid with semi-axes > 0");
    }
    std::size_t blocked = 0;
    for (int k = 0; k < grid.n(2); ++k) {
      for (int j = 0; j < grid.n(1); ++j) {
        for (int i = 0; i < grid.n(0); ++i) {
          if (contains(body, grid.centre(i, j, k))) {
            mask[(static_cast<std::size_t>(k) * static_cast<std::size_t>(grid.n(1)) +
                  static_cast<std::size_t>(j)) *
                     static_cast<std::size_t>(grid.n(0)) +
                 static_cast<std::size_t>(i)] = 1;
            ++blocked;
          }
        }
      }
    }
    if (blocked == 0) {
      throw FvInputError(file, where, describe(body),
                         "a body that contains at least one cell centre of " + grid.describe() +
                             " (larger than the cells there, inside the domain)");
    }
  }
  return mask;
}

}  // namespace rotorcouple::fv
