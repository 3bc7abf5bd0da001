#include "solvers/lbm/shapes.hpp"

#include "airloads/input_error.hpp"

namespace rotorcouple::lbm {
namespace {
struct Inside {
  const Vec3& p;
  bool operator()(const Sphere& s) const {
    const double dx = p[0] - s.centre[0], dy = p[1] - s.centre[1], dz = p[2] - s.centre[2];
    return dx * dx + dy * dy + dz * dz <= s.radius * s.radius;
  }
  bool operator()(const Box& b) const {
    for (int a = 0; a < 3; ++a) {
      if (p[a] < b.lower[a] || p[a] > b.upper[a]) return false;
    }
    return true;
  }
  bool operator()(const Ellipsoid& e) const {
    double sum = 0.0;
    for (int a = 0; a < 3; ++a) {
      const double d = (p[a] - e.centre[a]) / e.semi_axes[a];
      sum += d * d;
    }
    return sum <= 1.0;
  }
};
}  // namespace

bool contains(const Shape& shape, const Vec3& point) {
  return std::visit(Inside{point}, shape);
}

namespace {

bool all_positive(const Vec3& v) {
  return v[0] > 0.0 && v[1] > 0.0 && v[2] > 0.0;
}

Vec3 difference(const Vec3& a, const Vec3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}

Vec3 scaled(const Vec3& v, double factor) {
  return {v[0] * factor, v[1] * factor, v[2] * factor};
}

std::string vector_text(const Vec3& v, const std::string& unit) {
  return "(" + number_for_message(v[0]) + ", " + number_for_message(v[1]) + ", " +
         number_for_message(v[2]) + ") " + unit;
}

struct Rescale {
  const Vec3& origin;
  double inverse_spacing;
  Vec3 point(const Vec3& p) const { return scaled(difference(p, origin), inverse_spacing); }
  Shape operator()(const Sphere& s) const {
    return Sphere{point(s.centre), s.radius * inverse_spacing};
  }
  Shape operator()(const Box& b) const { return Box{point(b.lower), point(b.upper)}; }
  Shape operator()(const Ellipsoid& e) const {
    return Ellipsoid{point(e.centre), scaled(e.semi_axes, inverse_spacing)};
  }
};

struct Describe {
  const std::string& unit;
  std::string operator()(const Sphere& s) const {
    return "sphere at " + vector_text(s.centre, unit) + ", radius " + number_for_message(s.radius) +
           " " + unit;
  }
  std::string operator()(const Box& b) const {
    return "box " + vector_text(b.lower, unit) + " .. " + vector_text(b.upper, unit);
  }
  std::string operator()(const Ellipsoid& e) const {
    return "ellipsoid at " + vector_text(e.centre, unit) + ", semi-axes " +
           vector_text(e.semi_axes, unit);
  }
};

}  // namespace

bool has_volume(const Shape& shape) {
  if (const auto* s = std::get_if<Sphere>(&shape)) return s->radius > 0.0;
  if (const auto* b = std::get_if<Box>(&shape)) return all_positive(difference(b->upper, b->lower));
  return all_positive(std::get<Ellipsoid>(shape).semi_axes);
}

Shape rescaled(const Shape& shape, const Vec3& origin, double spacing) {
  return std::visit(Rescale{origin, 1.0 / spacing}, shape);
}

std::string describe(const Shape& shape, const std::string& unit) {
  return std::visit(Describe{unit}, shape);
}

}  // namespace rotorcouple::lbm
