#include "airloads/airload_map.hpp"

#include <cmath>
#include <string>

#include "airloads/input_error.hpp"

namespace rotorcouple::airloads {

namespace {
// The fields of each map type, so that one implementation serves both maps (and any map added
// later): arithmetic, validation, resampling and packing loop over these member pointers.
template <class Map>
struct MapFields;

template <>
struct MapFields<AirloadMap> {
  static constexpr std::array<Eigen::ArrayXXd AirloadMap::*, 3> members{
      &AirloadMap::M2cn, &AirloadMap::M2cc, &AirloadMap::M2cm};
  static constexpr std::array<std::string_view, 3> names{"M2cn", "M2cc", "M2cm"};
};

template <>
struct MapFields<InflowMap> {
  static constexpr std::array<Eigen::ArrayXXd InflowMap::*, 1> members{&InflowMap::inflow_ratio};
  static constexpr std::array<std::string_view, 1> names{"inflow_ratio"};
};

template <class Map>
constexpr std::size_t field_count = MapFields<Map>::members.size();

template <class Map>
using FieldScales = std::array<double, field_count<Map>>;

std::string qualified(std::string_view operation, std::string_view field) {
  return std::string(operation) + ": " + std::string(field);
}

template <class Map>
void require_shapes(const Map& map, std::string_view operation) {
  for (std::size_t f = 0; f < field_count<Map>; ++f)
    require_shape(map.grid, map.*MapFields<Map>::members[f],
                  qualified(operation, MapFields<Map>::names[f]));
}

template <class Map>
Map zero_map(const DiskGrid& grid) {
  require_nonempty(grid, "zeros");
  Map map;
  map.grid = grid;
  const auto n_r = static_cast<Eigen::Index>(grid.n_r());
  const auto n_psi = static_cast<Eigen::Index>(grid.n_psi());
  for (auto member : MapFields<Map>::members)
    (map.*member).setZero(n_r, n_psi);
  return map;
}

template <class Map>
void validate_map(const Map& map) {
  require_shapes(map, "validate");
  for (std::size_t f = 0; f < field_count<Map>; ++f)
    require_finite(map.*MapFields<Map>::members[f], MapFields<Map>::names[f]);
}

// a += sign * b
template <class Map>
void accumulate(Map& a, const Map& b, double sign, std::string_view operation) {
  require_same_grid(a.grid, b.grid, operation);
  require_shapes(a, operation);
  require_shapes(b, operation);
  for (auto member : MapFields<Map>::members)
    a.*member += sign * (b.*member);
}

template <class Map>
void scale(Map& a, double factor) {
  require_shapes(a, "operator*");
  for (auto member : MapFields<Map>::members)
    a.*member *= factor;
}

template <class Map>
double combined_l2(const Map& map, const FieldScales<Map>& scales) {
  require_shapes(map, "l2_norm");
  double sum = 0.0;
  for (std::size_t f = 0; f < field_count<Map>; ++f) {
    const double l2 = l2_norm(map.grid, map.*MapFields<Map>::members[f]);
    sum += scales[f] * scales[f] * l2 * l2;
  }
  return std::sqrt(sum);
}

template <class Map>
double combined_max(const Map& map, const FieldScales<Map>& scales) {
  require_shapes(map, "max_abs");
  double result = 0.0;
  for (std::size_t f = 0; f < field_count<Map>; ++f)
    result = std::max(result, scales[f] * max_abs(map.grid, map.*MapFields<Map>::members[f]));
  return result;
}

template <class Map>
Map resample_map(const Map& map, const DiskGrid& to, const ResampleOptions& options) {
  require_shapes(map, "resample");
  Map out;
  out.grid = to;
  for (auto member : MapFields<Map>::members)
    out.*member = resample(map.grid, map.*member, to, options);
  return out;
}

Eigen::ArrayXXd point_weights(const DiskGrid& grid, bool area_weighted) {
  if (area_weighted) return sqrt_area_weights(grid);
  return Eigen::ArrayXXd::Ones(static_cast<Eigen::Index>(grid.n_r()),
                               static_cast<Eigen::Index>(grid.n_psi()));
}

// Entry (i, k) of field f at f n_r N_psi + i + n_r k, times scales[f] (and sqrt(Δψ ω1_i) if
// area-weighted).
template <class Map>
Eigen::VectorXd pack(const Map& map, const FieldScales<Map>& scales, bool area_weighted) {
  require_shapes(map, "to_vector");
  const auto rows = static_cast<Eigen::Index>(map.grid.n_r());
  const auto cols = static_cast<Eigen::Index>(map.grid.n_psi());
  const Eigen::ArrayXXd weights = point_weights(map.grid, area_weighted);
  Eigen::VectorXd v(rows * cols * static_cast<Eigen::Index>(field_count<Map>));
  for (std::size_t f = 0; f < field_count<Map>; ++f)
    Eigen::Map<Eigen::ArrayXXd>(v.data() + static_cast<Eigen::Index>(f) * rows * cols, rows, cols) =
        scales[f] * weights * (map.*MapFields<Map>::members[f]);
  return v;
}

template <class Map>
Map unpack(const DiskGrid& grid, const Eigen::VectorXd& v, const FieldScales<Map>& scales,
           bool area_weighted) {
  Map map = zero_map<Map>(grid);
  const auto rows = static_cast<Eigen::Index>(grid.n_r());
  const auto cols = static_cast<Eigen::Index>(grid.n_psi());
  const auto expected = rows * cols * static_cast<Eigen::Index>(field_count<Map>);
  if (v.size() != expected)
    throw AirloadsInputError("", "from_vector", "a vector of length " + std::to_string(v.size()),
                             "length " + std::to_string(expected) + " (" +
                                 std::to_string(field_count<Map>) + " fields on " +
                                 grid.describe() + ")");
  for (std::size_t f = 0; f < field_count<Map>; ++f)
    if (!(scales[f] > 0.0))
      throw AirloadsInputError("", qualified("from_weighted_vector", MapFields<Map>::names[f]),
                               round_trip_text(scales[f]), "a weight > 0");
  const Eigen::ArrayXXd weights = point_weights(grid, area_weighted);
  for (std::size_t f = 0; f < field_count<Map>; ++f)
    map.*MapFields<Map>::members[f] =
        Eigen::Map<const Eigen::ArrayXXd>(v.data() + static_cast<Eigen::Index>(f) * rows * cols,
                                          rows, cols) /
        (scales[f] * weights);
  return map;
}

FieldScales<AirloadMap> scales_of(const AirloadWeights& w) {
  for (AirloadField f : all_airload_fields)
    if (!(w.of(f) >= 0.0) || !std::isfinite(w.of(f)))
      throw AirloadsInputError("", std::string("AirloadWeights.") + std::string(field_name(f)),
                               round_trip_text(w.of(f)), "a finite weight >= 0");
  return {w.M2cn, w.M2cc, w.M2cm};
}

constexpr FieldScales<InflowMap> unit_scale{1.0};
}  // namespace

std::string_view field_name(AirloadField field) {
  return MapFields<AirloadMap>::names[static_cast<std::size_t>(field)];
}

double AirloadWeights::of(AirloadField field) const {
  switch (field) {
    case AirloadField::M2cn:
      return M2cn;
    case AirloadField::M2cc:
      return M2cc;
    case AirloadField::M2cm:
      return M2cm;
  }
  return 0.0;
}

// ---- AirloadMap ---------------------------------------------------------------------------------
AirloadMap AirloadMap::zeros(const DiskGrid& grid) {
  return zero_map<AirloadMap>(grid);
}

const Eigen::ArrayXXd& AirloadMap::field(AirloadField f) const {
  return this->*MapFields<AirloadMap>::members[static_cast<std::size_t>(f)];
}
Eigen::ArrayXXd& AirloadMap::field(AirloadField f) {
  return this->*MapFields<AirloadMap>::members[static_cast<std::size_t>(f)];
}

void AirloadMap::validate() const {
  validate_map(*this);
}

AirloadMap& AirloadMap::operator+=(const AirloadMap& other) {
  accumulate(*this, other, 1.0, "AirloadMap +");
  return *this;
}
AirloadMap& AirloadMap::operator-=(const AirloadMap& other) {
  accumulate(*this, other, -1.0, "AirloadMap -");
  return *this;
}
AirloadMap& AirloadMap::operator*=(double factor) {
  scale(*this, factor);
  return *this;
}

AirloadMap operator+(AirloadMap a, const AirloadMap& b) {
  return a += b;
}
AirloadMap operator-(AirloadMap a, const AirloadMap& b) {
  return a -= b;
}
AirloadMap operator-(AirloadMap a) {
  return a *= -1.0;
}
AirloadMap operator*(AirloadMap a, double factor) {
  return a *= factor;
}
AirloadMap operator*(double factor, AirloadMap a) {
  return a *= factor;
}

double l2_norm(const AirloadMap& map, const AirloadWeights& weights) {
  return combined_l2(map, scales_of(weights));
}
double rms(const AirloadMap& map, const AirloadWeights& weights) {
  return l2_norm(map, weights) / std::sqrt(annulus_area(map.grid));
}
double max_abs(const AirloadMap& map, const AirloadWeights& weights) {
  return combined_max(map, scales_of(weights));
}

AirloadSample interpolate(const AirloadMap& map, double r_R, double psi_rad,
                          RadialExtrapolation radial) {
  require_shapes(map, "interpolate");
  const BilinearStencil s = bilinear_stencil(map.grid, r_R, psi_rad, radial);
  return {s.apply(map.M2cn), s.apply(map.M2cc), s.apply(map.M2cm)};
}

AirloadMap resample(const AirloadMap& map, const DiskGrid& to, const ResampleOptions& options) {
  return resample_map(map, to, options);
}

AirloadHarmonics azimuthal_harmonics(const AirloadMap& map, int max_order) {
  require_shapes(map, "azimuthal_harmonics");
  return {azimuthal_harmonics(map.grid, map.M2cn, max_order),
          azimuthal_harmonics(map.grid, map.M2cc, max_order),
          azimuthal_harmonics(map.grid, map.M2cm, max_order)};
}

Eigen::VectorXd to_vector(const AirloadMap& map) {
  return pack(map, {1.0, 1.0, 1.0}, false);
}
AirloadMap airload_map_from_vector(const DiskGrid& grid, const Eigen::VectorXd& vector) {
  return unpack<AirloadMap>(grid, vector, {1.0, 1.0, 1.0}, false);
}
Eigen::VectorXd to_weighted_vector(const AirloadMap& map, const AirloadWeights& weights) {
  return pack(map, scales_of(weights), true);
}
AirloadMap airload_map_from_weighted_vector(const DiskGrid& grid, const Eigen::VectorXd& vector,
                                            const AirloadWeights& weights) {
  return unpack<AirloadMap>(grid, vector, scales_of(weights), true);
}

// ---- InflowMap ----------------------------------------------------------------------------------
InflowMap InflowMap::zeros(const DiskGrid& grid) {
  return zero_map<InflowMap>(grid);
}
void InflowMap::validate() const {
  validate_map(*this);
}

InflowMap& InflowMap::operator+=(const InflowMap& other) {
  accumulate(*this, other, 1.0, "InflowMap +");
  return *this;
}
InflowMap& InflowMap::operator-=(const InflowMap& other) {
  accumulate(*this, other, -1.0, "InflowMap -");
  return *this;
}
InflowMap& InflowMap::operator*=(double factor) {
  scale(*this, factor);
  return *this;
}

InflowMap operator+(InflowMap a, const InflowMap& b) {
  return a += b;
}
InflowMap operator-(InflowMap a, const InflowMap& b) {
  return a -= b;
}
InflowMap operator-(InflowMap a) {
  return a *= -1.0;
}
InflowMap operator*(InflowMap a, double factor) {
  return a *= factor;
}
InflowMap operator*(double factor, InflowMap a) {
  return a *= factor;
}

double l2_norm(const InflowMap& map) {
  return combined_l2(map, unit_scale);
}
double rms(const InflowMap& map) {
  return l2_norm(map) / std::sqrt(annulus_area(map.grid));
}
double max_abs(const InflowMap& map) {
  return combined_max(map, unit_scale);
}

double interpolate(const InflowMap& map, double r_R, double psi_rad, RadialExtrapolation radial) {
  require_shapes(map, "interpolate");
  return interpolate(map.grid, map.inflow_ratio, r_R, psi_rad, radial);
}

InflowMap resample(const InflowMap& map, const DiskGrid& to, const ResampleOptions& options) {
  return resample_map(map, to, options);
}

AzimuthalHarmonics azimuthal_harmonics(const InflowMap& map, int max_order) {
  require_shapes(map, "azimuthal_harmonics");
  return azimuthal_harmonics(map.grid, map.inflow_ratio, max_order);
}

Eigen::VectorXd to_vector(const InflowMap& map) {
  return pack(map, unit_scale, false);
}
InflowMap inflow_map_from_vector(const DiskGrid& grid, const Eigen::VectorXd& vector) {
  return unpack<InflowMap>(grid, vector, unit_scale, false);
}

}  // namespace rotorcouple::airloads
