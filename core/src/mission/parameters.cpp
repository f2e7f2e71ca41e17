#include "uavplan/mission/parameters.hpp"

#include <cmath>

#include "uavplan/io/number_text.hpp"

namespace uavplan::mission {

std::string limit_text(double v) {
  // 1e6 rather than 1000000, 2^52 rather than 4503599627370496: as a person
  // writes a limit.
  if (v >= 1e6 && v <= 1e15) {
    const double exponent = std::round(std::log10(v));
    if (std::pow(10.0, exponent) == v) return "1e" + io::number_text(exponent);
  }
  if (v >= 0x1p40 && v <= 0x1p62) {
    const double power = std::round(std::log2(v));
    if (std::ldexp(1.0, static_cast<int>(power)) == v) return "2^" + io::number_text(power);
  }
  return io::number_text(v);
}

namespace {
std::string with_unit(const std::string& text, std::string_view unit) {
  return unit.empty() ? text : text + " " + std::string(unit);
}
}  // namespace

std::string interval_text(const Range& r) {
  // (Appended, not operator+: GCC 12's -Wrestrict misreads "(" + string.)
  std::string text(r.lo_open ? "(" : "[");
  text += limit_text(r.lo);
  text += ", ";
  text += limit_text(r.hi);
  text += r.hi_open ? ")" : "]";
  return text;
}

std::string expected_text(const Parameter& p) {
  const Range& r = p.range;
  if (p.integer) {
    const std::string text = "an integer in " + limit_text(r.lo) + ".." + limit_text(r.hi);
    return p.word.empty() ? text : text + " or " + std::string(p.word);
  }
  if (!r.lo_open && !r.hi_open) return with_unit(limit_text(r.lo) + " to " + limit_text(r.hi), p.unit);
  if (r.lo_open && r.lo == 0 && !r.hi_open) return with_unit("a positive number in " + interval_text(r), p.unit);
  return with_unit("a number in " + interval_text(r), p.unit);
}

std::string range_text(const Parameter& p) {
  const Range& r = p.range;
  if (!r.lo_open && !r.hi_open) return limit_text(r.lo) + "-" + limit_text(r.hi);
  return interval_text(r);
}

}  // namespace uavplan::mission
