#include "adapters/flow_slice.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "airloads/text_file.hpp"

namespace rotorcouple::adapters {
namespace {

constexpr int max_samples_per_axis = 400;

// Which case-frame axis the plane's horizontal coordinate runs along (0: x, 1: y) and the fixed
// coordinate of the other horizontal axis.
struct Plane {
  int along = 0;
  double at_m = 0.0;
};

Plane choose_plane(const std::vector<airloads::RotorGeometry>& rotors) {
  const airloads::RotorGeometry& first = rotors.front();
  // "Same" to a thousandth of the radius: hub positions in a case are exact numbers.
  const double tolerance = 1e-3 * first.radius_m;
  bool same_y = true, same_x = true;
  for (const airloads::RotorGeometry& r : rotors) {
    same_y = same_y && std::abs(r.position_m.y() - first.position_m.y()) <= tolerance;
    same_x = same_x && std::abs(r.position_m.x() - first.position_m.x()) <= tolerance;
  }
  if (!same_y && same_x) return {1, first.position_m.x()};
  return {0, first.position_m.y()};
}

// Sample positions from lo to hi (cell centres of a spacing no finer than `spacing`).
std::vector<double> samples(double lo, double hi, double spacing) {
  const double length = hi - lo;
  const int n =
      std::clamp(static_cast<int>(std::floor(length / spacing + 1e-9)), 1, max_samples_per_axis);
  const double h = length / n;
  std::vector<double> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
    v[static_cast<std::size_t>(i)] = lo + (i + 0.5) * h;
  return v;
}

}  // namespace

void write_flow_slice(const std::filesystem::path& file, const VelocityAt& velocity,
                      const FlowSliceBox& box, const std::vector<airloads::RotorGeometry>& rotors) {
  if (rotors.empty()) throw std::invalid_argument("write_flow_slice: no rotors");
  if (!((box.hi_m - box.lo_m).minCoeff() > 0.0) || !(box.spacing_m > 0.0))
    throw std::invalid_argument("write_flow_slice: empty box or spacing <= 0");
  const Plane plane = choose_plane(rotors);
  const int across = 1 - plane.along;
  const double at = std::clamp(plane.at_m, box.lo_m[across], box.hi_m[across]);
  const std::vector<double> a =
      samples(box.lo_m[plane.along], box.hi_m[plane.along], box.spacing_m);
  const std::vector<double> z = samples(box.lo_m.z(), box.hi_m.z(), box.spacing_m);

  std::ostringstream out;
  out.precision(7);
  const char axis = plane.along == 0 ? 'x' : 'y';
  out << "# rotorcouple flow slice: plane " << (across == 0 ? 'x' : 'y') << " = " << at
      << " m through the rotor axis\n# " << axis << "_m z_m speed_m_s w_m_s\n";
  for (const double ai : a) {
    for (const double zk : z) {
      Eigen::Vector3d p;
      p[plane.along] = ai;
      p[across] = at;
      p.z() = zk;
      const Eigen::Vector3d u = velocity(p);
      out << ai << ' ' << zk << ' ' << u.norm() << ' ' << u.z() << '\n';
    }
    out << '\n';
  }
  airloads::write_text_file_atomically(file, out.str());
}

}  // namespace rotorcouple::adapters
