#include "trim/trim_definition.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <set>
#include <utility>

#include "airloads/input_error.hpp"
#include "trim/trim_error.hpp"

namespace rotorcouple::trim {
namespace {

template <class Kind>
struct KindName {
  Kind kind;
  std::string_view name;
};

constexpr std::array<KindName<UnknownKind>, 12> unknown_names{{
    {UnknownKind::collective, "collective"},
    {UnknownKind::cyclic_cos, "cyclic_cos"},
    {UnknownKind::cyclic_sin, "cyclic_sin"},
    {UnknownKind::shaft_pitch, "shaft_pitch"},
    {UnknownKind::shaft_roll, "shaft_roll"},
    {UnknownKind::fuselage_pitch, "fuselage_pitch"},
    {UnknownKind::fuselage_roll, "fuselage_roll"},
    {UnknownKind::pedal, "pedal"},
    {UnknownKind::pilot_collective, "pilot_collective"},
    {UnknownKind::pilot_longitudinal, "pilot_longitudinal"},
    {UnknownKind::pilot_lateral, "pilot_lateral"},
    {UnknownKind::other, "other"},
}};

constexpr std::array<KindName<TargetKind>, 13> target_names{{
    {TargetKind::thrust_coefficient, "CT"},
    {TargetKind::thrust, "thrust_N"},
    {TargetKind::flap_cos, "flap_cos"},
    {TargetKind::flap_sin, "flap_sin"},
    {TargetKind::hub_roll_moment, "hub_roll_moment_Nm"},
    {TargetKind::hub_pitch_moment, "hub_pitch_moment_Nm"},
    {TargetKind::force_x, "X_N"},
    {TargetKind::force_y, "Y_N"},
    {TargetKind::force_z, "Z_N"},
    {TargetKind::moment_x, "L_Nm"},
    {TargetKind::moment_y, "M_Nm"},
    {TargetKind::moment_z, "N_Nm"},
    {TargetKind::other, "other"},
}};

template <class Kind, std::size_t N>
std::string_view name_of(const std::array<KindName<Kind>, N>& table, Kind kind) {
  for (const auto& entry : table)
    if (entry.kind == kind) return entry.name;
  return "unknown";
}

template <class Kind, std::size_t N>
std::optional<Kind> kind_of(const std::array<KindName<Kind>, N>& table, std::string_view name) {
  for (const auto& entry : table)
    if (entry.name == name) return entry.kind;
  return std::nullopt;
}

std::string path(std::string_view list, std::size_t index, std::string_view key) {
  return "/" + std::string(list) + "/" + std::to_string(index) + "/" + std::string(key);
}

[[noreturn]] void fail(std::string location, std::string value, std::string expected) {
  throw TrimInputError("", std::move(location), std::move(value), std::move(expected));
}

// Default name "<rotor>/<kind>" or "<kind>", and the rotor given exactly for rotor kinds.
std::string resolve_name(std::string_view list, std::size_t index, bool rotor_kind,
                         const std::string& rotor, const std::string& name,
                         std::string_view kind_name) {
  if (rotor_kind && rotor.empty())
    fail(path(list, index, "rotor"), "\"\"",
         "the name of the rotor this " + std::string(kind_name) + " belongs to");
  if (!rotor_kind && !rotor.empty())
    fail(path(list, index, "rotor"), "\"" + rotor + "\"",
         "no rotor: " + std::string(kind_name) + " belongs to the vehicle");
  if (!name.empty()) return name;
  return rotor_kind ? rotor + "/" + std::string(kind_name) : std::string(kind_name);
}

void resolve_unknown(TrimUnknown& u, std::size_t i) {
  const std::string_view kind = to_string(u.kind);
  u.name = resolve_name("unknowns", i, is_rotor_unknown(u.kind), u.rotor, u.name, kind);
  if (std::isnan(u.lower) || std::isnan(u.upper) || !(u.lower < u.upper))
    fail(path("unknowns", i, "upper"), significant_text(u.upper, 10),
         "an upper bound > the lower bound " + significant_text(u.lower, 10));
  if (!std::isfinite(u.initial) || u.initial < u.lower || u.initial > u.upper)
    fail(path("unknowns", i, "initial"), significant_text(u.initial, 10),
         "a starting value within [" + significant_text(u.lower, 10) + ", " +
             significant_text(u.upper, 10) + "]");
  if (u.step == 0.0) {
    if (u.kind == UnknownKind::other)
      fail(path("unknowns", i, "step"), "0",
           "a finite-difference step > 0 in the unknown's unit (kind \"other\" has no default)");
    u.step = default_angle_step_rad;
  }
  if (!(u.step > 0.0) || !std::isfinite(u.step))
    fail(path("unknowns", i, "step"), significant_text(u.step, 10), "a finite-difference step > 0");
  // At most half the bound range, so that a one-sided difference fits inside the bounds from
  // any point within them.
  if (!(2.0 * u.step <= u.upper - u.lower))
    fail(path("unknowns", i, "step"), significant_text(u.step, 10),
         "a finite-difference step at most half the bound range " +
             significant_text(u.upper - u.lower, 10));
  if (!(u.max_change > 0.0))
    fail(path("unknowns", i, "max_change"), significant_text(u.max_change, 10),
         "a largest change per iteration > 0 (infinity: no limit)");
}

void resolve_target(TrimTarget& t, std::size_t i) {
  const std::string_view kind = to_string(t.kind);
  t.name = resolve_name("targets", i, is_rotor_target(t.kind), t.rotor, t.name, kind);
  if (!std::isfinite(t.value))
    fail(path("targets", i, "value"), significant_text(t.value, 10), "a finite target value");
  if (t.scale == 0.0) {
    if ((t.kind == TargetKind::thrust_coefficient || t.kind == TargetKind::thrust) &&
        t.value != 0.0)
      t.scale = std::fabs(t.value);
    else if (t.kind == TargetKind::flap_cos || t.kind == TargetKind::flap_sin)
      t.scale = 1.0;
    else
      fail(path("targets", i, "scale"), "0",
           "a residual scale > 0 (the size of an error that matters for " + std::string(kind) +
               "; it has no default" + (t.value == 0.0 ? " for a zero target)" : ")"));
  }
  if (!(t.scale > 0.0) || !std::isfinite(t.scale))
    fail(path("targets", i, "scale"), significant_text(t.scale, 10), "a finite residual scale > 0");
}

}  // namespace

std::string_view to_string(UnknownKind kind) {
  return name_of(unknown_names, kind);
}
std::string_view to_string(TargetKind kind) {
  return name_of(target_names, kind);
}
std::optional<UnknownKind> unknown_kind_from_string(std::string_view name) {
  return kind_of(unknown_names, name);
}
std::optional<TargetKind> target_kind_from_string(std::string_view name) {
  return kind_of(target_names, name);
}

bool is_rotor_unknown(UnknownKind kind) {
  return kind == UnknownKind::collective || kind == UnknownKind::cyclic_cos ||
         kind == UnknownKind::cyclic_sin;
}

bool is_rotor_target(TargetKind kind) {
  switch (kind) {
    case TargetKind::thrust_coefficient:
    case TargetKind::thrust:
    case TargetKind::flap_cos:
    case TargetKind::flap_sin:
    case TargetKind::hub_roll_moment:
    case TargetKind::hub_pitch_moment:
      return true;
    default:
      return false;
  }
}

TrimUnknown rotor_unknown(UnknownKind kind, std::string rotor, double initial_rad) {
  TrimUnknown u;
  u.kind = kind;
  u.rotor = std::move(rotor);
  u.initial = initial_rad;
  return u;
}

TrimUnknown vehicle_unknown(UnknownKind kind, double initial_rad) {
  TrimUnknown u;
  u.kind = kind;
  u.initial = initial_rad;
  return u;
}

TrimTarget rotor_target(TargetKind kind, std::string rotor, double value, double scale) {
  TrimTarget t;
  t.kind = kind;
  t.rotor = std::move(rotor);
  t.value = value;
  t.scale = scale;
  return t;
}

TrimTarget vehicle_target(TargetKind kind, double value, double scale) {
  TrimTarget t;
  t.kind = kind;
  t.value = value;
  t.scale = scale;
  return t;
}

TrimDefinition validated(TrimDefinition d) {
  if (d.unknowns.empty()) fail("/unknowns", "[]", "at least one unknown");
  if (d.targets.empty()) fail("/targets", "[]", "at least one target");
  std::set<std::string> names;
  for (std::size_t i = 0; i < d.unknowns.size(); ++i) {
    resolve_unknown(d.unknowns[i], i);
    if (!names.insert(d.unknowns[i].name).second)
      fail(path("unknowns", i, "name"), "\"" + d.unknowns[i].name + "\"",
           "a name not used by another unknown");
  }
  names.clear();
  for (std::size_t i = 0; i < d.targets.size(); ++i) {
    resolve_target(d.targets[i], i);
    if (!names.insert(d.targets[i].name).second)
      fail(path("targets", i, "name"), "\"" + d.targets[i].name + "\"",
           "a name not used by another target");
  }
  if (d.objective && (!(d.objective->scale > 0.0) || !std::isfinite(d.objective->scale)))
    fail("/objective/scale", significant_text(d.objective->scale, 10),
         "a finite objective scale > 0");
  return d;
}

}  // namespace rotorcouple::trim
