#pragma once
// Every number of a mission file, declared once: its key, its unit, its
// range and the field it sets, side by side (ArduPilot's @Units/@Range,
// OMPL's declareParam(name, setter, getter, range)). The mission reader, the
// limits check (check_limits), the DDS request check, the CLI's option
// ranges and the limits column of docs/mission-file.md (checked by a test)
// all read this table, and the IDL's bounds are static_asserted against it.
//
// Adding a number to the mission file: its field in mission.hpp and one
// line here. The reader of its mapping reads it, the limits check and the
// DDS check enforce it, and the docs test asks for its row.
#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

#include "uavplan/mission/limits.hpp"
#include "uavplan/mission/mission.hpp"

namespace uavplan::mission {

/// The values a key takes: [lo, hi], either end open.
struct Range {
  double lo = 0;
  double hi = 0;
  bool lo_open = false;
  bool hi_open = false;
  /// False for NaN.
  [[nodiscard]] constexpr bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
};
constexpr Range closed(double lo, double hi) { return {lo, hi, false, false}; }
constexpr Range above(double lo, double hi) { return {lo, hi, true, false}; }  ///< (lo, hi]
constexpr Range below(double lo, double hi) { return {lo, hi, false, true}; }  ///< [lo, hi)

/// Reads and writes one number of a Mission (nullopt: an optional field not given).
struct Accessor {
  std::optional<double> (*get)(const Mission&) = nullptr;
  void (*set)(Mission&, double) = nullptr;
  [[nodiscard]] constexpr bool valid() const { return get != nullptr; }
};

namespace detail {
template <auto Member, auto... Rest>
constexpr decltype(auto) member(auto& object) {
  if constexpr (sizeof...(Rest) == 0)
    return (object.*Member);
  else
    return member<Rest...>(object.*Member);
}
template <class T>
struct is_optional : std::false_type {};
template <class T>
struct is_optional<std::optional<T>> : std::true_type {};

template <auto... Members>
struct Field {
  static std::optional<double> get(const Mission& m) {
    const auto& f = member<Members...>(m);
    if constexpr (is_optional<std::remove_cvref_t<decltype(f)>>::value) {
      if (!f) return std::nullopt;
      return static_cast<double>(*f);
    } else {
      return static_cast<double>(f);
    }
  }
  static void set(Mission& m, double v) {
    auto& f = member<Members...>(m);
    using T = std::remove_cvref_t<decltype(f)>;
    if constexpr (is_optional<T>::value)
      f = static_cast<typename T::value_type>(v);
    else
      f = static_cast<T>(v);
  }
};
}  // namespace detail

/// The field at the end of a member path: field<&Mission::vehicle, &Vehicle::safety_radius_m>.
template <auto... Members>
inline constexpr Accessor field{&detail::Field<Members...>::get, &detail::Field<Members...>::set};

/// Which energy model a key belongs to: a momentum key is checked only
/// with `model: momentum` (its values mean nothing to the paper's model).
enum class Model { any, momentum, paper };

struct Parameter {
  std::string_view key;   ///< the path in the mission file; `[]` marks a list item
  std::string_view unit;  ///< SI; empty for a factor or a count
  Range range;
  bool integer = false;
  /// The Mission field; none for a number that is not one field (an
  /// obstacle's, a position's): its reader checks it against `range`.
  Accessor field{};
  Model model = Model::any;
  std::string_view word{};  ///< a word the key takes besides numbers (planner.waypoints: auto)
  double word_value = 0;    ///< the value that word stands for in the field

  [[nodiscard]] constexpr std::string_view parent() const {
    const auto dot = key.rfind('.');
    return dot == std::string_view::npos ? std::string_view{} : key.substr(0, dot);
  }
  [[nodiscard]] constexpr std::string_view name() const {
    const auto dot = key.rfind('.');
    return dot == std::string_view::npos ? key : key.substr(dot + 1);
  }
  /// A number the key takes: in range, integral where it must be.
  [[nodiscard]] constexpr bool accepts(double v) const {
    return range.contains(v) && (!integer || static_cast<double>(static_cast<long long>(v)) == v);
  }
  /// A value the field may hold: one the key takes, or its word's.
  [[nodiscard]] constexpr bool holds(double v) const { return accepts(v) || (!word.empty() && v == word_value); }
};

constexpr Parameter real(std::string_view key, std::string_view unit, Range range, Accessor f = {},
                         Model model = Model::any) {
  return {key, unit, range, false, f, model};
}
constexpr Parameter count(std::string_view key, double lo, double hi, Accessor f = {}, Model model = Model::any) {
  return {key, "", closed(lo, hi), true, f, model};
}

namespace table {
namespace L = limits;
using M = Mission;
using V = Vehicle;
using E = EnergyParams;
using Mo = MomentumParams;
using P = PlannerSettings;
inline constexpr Range kLatitude = closed(-90, 90);
inline constexpr Range kLongitude = closed(-180, 180);
inline constexpr Range kElevation = closed(L::kMinElevationM, L::kMaxElevationM);
inline constexpr Range kCoordinate = closed(-L::kMaxCoordinateM, L::kMaxCoordinateM);
inline constexpr Range kPower = closed(0, L::kMaxPowerW);
inline constexpr Range kClearance = closed(0, L::kMaxSafetyRadiusM);
inline constexpr Range kRate = closed(L::kMinRateMps, L::kMaxSpeedMps);
inline constexpr Range kWeight = closed(0, L::kMaxWeight);
inline constexpr double kMaxSeed = 4503599627370496.0;  // 2^52: exact in a double, and in JSON

// clang-format off
inline constexpr std::array kParameters{
  real("area.origin.lat", "degrees", kLatitude),
  real("area.origin.lon", "degrees", kLongitude),
  real("area.ref_alt_m", "m AMSL", kElevation),
  real("area.height_m", "m", above(0, L::kMaxHeightM), field<&M::world, &world::World::area, &world::Area::height_m>),
  real("terrain.flat_m", "m AMSL", kElevation),
  real("start.lat", "degrees", kLatitude),
  real("start.lon", "degrees", kLongitude),
  real("start.agl_m", "m", above(0, L::kMaxHeightM)),
  real("goal.lat", "degrees", kLatitude),
  real("goal.lon", "degrees", kLongitude),
  real("goal.agl_m", "m", above(0, L::kMaxHeightM)),
  real("obstacles[].lat", "degrees", kLatitude),
  real("obstacles[].lon", "degrees", kLongitude),
  real("obstacles[].x", "m", kCoordinate),
  real("obstacles[].y", "m", kCoordinate),
  real("obstacles[].radius_m", "m", above(0, L::kMaxObstacleRadiusM)),
  real("obstacles[].height_m", "m", above(0, L::kMaxHeightM)),
  real("obstacles[].severity", "", closed(0, L::kMaxSeverity)),
  // A mission of several legs is planned in one process: these never cross DDS (no field).
  real("visit.hold_s", "s", closed(0, 3600)),
  real("visit.points[].lat", "degrees", kLatitude),
  real("visit.points[].lon", "degrees", kLongitude),
  real("visit.points[].x", "m", kCoordinate),
  real("visit.points[].y", "m", kCoordinate),
  real("visit.points[].agl_m", "m", above(0, L::kMaxHeightM)),
  real("visit.points[].side_deg", "deg", closed(-360, 360)),
  real("visit.points[].standoff_m", "m", kClearance),
  real("no_fly[].margin_m", "m", kClearance),
  real("obstacles_from.radius_m", "m", closed(1e-3, L::kMaxObstacleRadiusM)),
  real("obstacles_from.height_m", "m", closed(1e-3, L::kMaxHeightM)),
  real("obstacles_from.severity", "", closed(0, L::kMaxSeverity)),
  real("vehicle.safety_radius_m", "m", kClearance, field<&M::vehicle, &V::safety_radius_m>),
  real("vehicle.cruise_speed_mps", "m/s", closed(L::kMinSpeedMps, L::kMaxSpeedMps), field<&M::vehicle, &V::cruise_speed_mps>),
  // a_max below g: the flight profile's thrust never points down.
  real("vehicle.accel_max_mps2", "m/s^2", below(L::kMinAccelMps2, L::kGravityMps2), field<&M::vehicle, &V::accel_max_mps2>),
  real("vehicle.climb_max_mps", "m/s", kRate, field<&M::vehicle, &V::climb_max_mps>),
  real("vehicle.descent_max_mps", "m/s", kRate, field<&M::vehicle, &V::descent_max_mps>),
  real("vehicle.airspeed_max_mps", "m/s", closed(L::kMinSpeedMps, L::kMaxAirspeedMps), field<&M::vehicle, &V::airspeed_max_mps>),
  real("vehicle.warn_clearance_m", "m", kClearance, field<&M::vehicle, &V::warn_clearance_m>),
  real("vehicle.wp_radius_m", "m", kClearance, field<&M::vehicle, &V::wp_radius_m>),
  real("vehicle.acceptance_radius_m", "m", kClearance, field<&M::vehicle, &V::acceptance_radius_m>),
  // ArduCopter's waypoint navigation (cost-model.md 4f): WPNAV_JERK, WPNAV_ACCEL_C (0: twice accel_max_mps2),
  // WPNAV_ACCEL_Z, ANGLE_MAX, in the ranges ArduPilot allows them.
  real("vehicle.jerk_max_mps3", "m/s^3", closed(0.1, 50), field<&M::vehicle, &V::jerk_max_mps3>),
  real("vehicle.accel_corner_mps2", "m/s^2", closed(0, 50), field<&M::vehicle, &V::accel_corner_mps2>),
  real("vehicle.accel_z_max_mps2", "m/s^2", below(L::kMinAccelMps2, L::kGravityMps2), field<&M::vehicle, &V::accel_z_max_mps2>),
  real("vehicle.tilt_max_deg", "deg", closed(10, 80), field<&M::vehicle, &V::tilt_max_deg>),
  real("vehicle.energy.e_max_j", "J", closed(1, L::kMaxBatteryJ), field<&M::vehicle, &V::energy, &E::e_max_j>),
  real("vehicle.energy.reserve", "", below(0, 1), field<&M::vehicle, &V::energy, &E::reserve>),
  real("vehicle.energy.p_hover_w", "W", kPower, field<&M::vehicle, &V::energy, &E::p_hover_w>, Model::paper),
  real("vehicle.energy.alpha", "W s^2/m^2", closed(0, L::kMaxPowerCoefficient), field<&M::vehicle, &V::energy, &E::alpha>, Model::paper),
  real("vehicle.energy.beta", "W s^4/m^2", closed(0, L::kMaxPowerCoefficient), field<&M::vehicle, &V::energy, &E::beta>, Model::paper),
  real("vehicle.energy.dt_s", "s", closed(L::kMinDtS, L::kMaxDtS), field<&M::vehicle, &V::energy, &E::dt_s>, Model::paper),
  real("vehicle.energy.mass_kg", "kg", closed(L::kMinPhysicalValue, L::kMaxMassKg), field<&M::vehicle, &V::energy, &E::momentum, &Mo::mass_kg>, Model::momentum),
  count("vehicle.energy.rotors", 1, L::kMaxRotors, field<&M::vehicle, &V::energy, &E::momentum, &Mo::rotors>, Model::momentum),
  real("vehicle.energy.rotor_radius_m", "m", closed(L::kMinPhysicalValue, L::kMaxRotorRadiusM), field<&M::vehicle, &V::energy, &E::momentum, &Mo::rotor_radius_m>, Model::momentum),
  real("vehicle.energy.drag_area_m2", "m^2", closed(0, L::kMaxDragAreaM2), field<&M::vehicle, &V::energy, &E::momentum, &Mo::drag_area_m2>, Model::momentum),
  real("vehicle.energy.profile_power_w", "W", kPower, field<&M::vehicle, &V::energy, &E::momentum, &Mo::profile_power_w>, Model::momentum),
  real("vehicle.energy.tip_speed_mps", "m/s", closed(L::kMinPhysicalValue, L::kMaxTipSpeedMps), field<&M::vehicle, &V::energy, &E::momentum, &Mo::tip_speed_mps>, Model::momentum),
  real("vehicle.energy.induced_factor", "", closed(0, L::kMaxInducedFactor), field<&M::vehicle, &V::energy, &E::momentum, &Mo::induced_factor>, Model::momentum),
  real("vehicle.energy.hover_power_w", "W", kPower, field<&M::vehicle, &V::energy, &E::momentum, &Mo::hover_power_w>, Model::momentum),
  real("vehicle.energy.efficiency", "", above(0, 1), field<&M::vehicle, &V::energy, &E::momentum, &Mo::efficiency>, Model::momentum),
  real("vehicle.energy.avionics_w", "W", kPower, field<&M::vehicle, &V::energy, &E::momentum, &Mo::avionics_w>, Model::momentum),
  real("vehicle.energy.air_density", "kg/m^3", closed(L::kMinPhysicalValue, L::kMaxAirDensity), field<&M::vehicle, &V::energy, &E::momentum, &Mo::air_density>, Model::momentum),
  real("wind.speed_mps", "m/s", closed(0, L::kMaxAirspeedMps), field<&M::wind, &Wind::speed_mps>),
  real("wind.from_deg", "degrees", closed(0, 360), field<&M::wind, &Wind::from_deg>),
  real("weights.range", "", kWeight, field<&M::weights, &Weights::range>),
  real("weights.safe", "", kWeight, field<&M::weights, &Weights::safe>),
  real("weights.task", "", kWeight, field<&M::weights, &Weights::task>),
  real("weights.energy", "", kWeight, field<&M::weights, &Weights::energy>),
  Parameter{"planner.waypoints", "", closed(1, L::kMaxWaypoints), true, field<&M::planner, &P::waypoints>, Model::any, "auto", 0},
  count("planner.particles", 2, 10'000, field<&M::planner, &P::particles>),
  count("planner.iterations", 1, 1'000'000, field<&M::planner, &P::iterations>),
  count("planner.seed", 0, kMaxSeed, field<&M::planner, &P::seed>),
  count("planner.islands", 1, 256, field<&M::planner, &P::islands>),
  count("planner.migration.interval", 1, 1'000'000, field<&M::planner, &P::migration, &Migration::interval>),
  // At most what one DDS migrant batch carries (MAX_MIGRANTS).
  count("planner.migration.migrants", 0, 256, field<&M::planner, &P::migration, &Migration::migrants>),
  count("planner.migration.timeout_ms", 0, 3'600'000, field<&M::planner, &P::migration, &Migration::timeout_ms>),
  real("planner.deadline_s", "s", closed(1e-3, L::kMaxDeadlineS), field<&M::planner, &P::deadline_s>),
  count("task_samples_per_segment", 1, 1'000, field<&M::planner, &P::task_samples_per_segment>),
};
// clang-format on
}  // namespace table

using table::kParameters;

/// A key that takes text rather than a number: a name (a spreadsheet's
/// header) of at most `max_bytes`, or one of `words`. Declared here like the
/// numbers, so that the reader and docs/mission-file.md's limits column
/// (checked by a test) say the same.
struct TextParameter {
  std::string_view key;
  std::string_view limits;    ///< the limits column of docs/mission-file.md
  std::size_t max_bytes = 0;  ///< a name's longest; 0 for a word
  std::array<std::string_view, 2> words{};
};
namespace table {
inline constexpr std::string_view kHeaderLimit = "a header of the file, at most 64 bytes";
inline constexpr std::array kTextParameters{
    TextParameter{"obstacles_from.columns.id", kHeaderLimit, 64},
    TextParameter{"obstacles_from.columns.radius_m", kHeaderLimit, 64},
    TextParameter{"obstacles_from.columns.diameter_m", kHeaderLimit, 64},
    TextParameter{"obstacles_from.columns.height_m", kHeaderLimit, 64},
    TextParameter{"obstacles_from.columns.lat", kHeaderLimit, 64},
    TextParameter{"obstacles_from.columns.lon", kHeaderLimit, 64},
    TextParameter{"obstacles_from.decimal", "point or comma", 0, {"point", "comma"}},
};
}  // namespace table
using table::kTextParameters;

/// The text table's entry for `key` (a compile error in a constant expression when absent).
constexpr const TextParameter& text_parameter(std::string_view key) {
  for (const auto& p : kTextParameters)
    if (p.key == key) return p;
  throw std::invalid_argument("no mission text parameter " + std::string(key));
}

/// The table's entry for `key`; in a constant expression, a key not in the
/// table is a compile error.
constexpr const Parameter& parameter(std::string_view key) {
  for (const auto& p : kParameters)
    if (p.key == key) return p;
  throw std::invalid_argument("no mission parameter " + std::string(key));
}

/// What a value of `p` must be, for messages: "0.1 to 50 m/s",
/// "an integer in 1..64", "a number in [0, 1)".
std::string expected_text(const Parameter& p);
/// The range as docs/mission-file.md's limits column writes it: "0.1-50",
/// "(0, 1000]".
std::string range_text(const Parameter& p);
/// A limit as the docs and messages write it: 1e6, 2^52, else number_text.
std::string limit_text(double v);
/// "[0, 1e6]", "(0, 1000]".
std::string interval_text(const Range& r);

}  // namespace uavplan::mission
