#include "uavplan/cost/paper_energy.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace uavplan::cost {

PaperEnergy::PaperEnergy(const mission::EnergyParams& params, double cruise_speed_mps)
    : params_(params), speed_(cruise_speed_mps) {}

namespace {

// floor and ceil of a non-negative finite x as counts: a conversion rather
// than a libm call (baseline x86-64 has no roundsd). Exact below 2^53.
std::size_t floor_count(double x) { return static_cast<std::size_t>(x); }
std::size_t ceil_count(double x) {
  const auto t = static_cast<std::size_t>(x);
  return static_cast<double>(t) < x ? t + 1 : t;
}

double path_length(const Vec3* p, std::size_t n) {
  double length = 0;
  for (std::size_t j = 0; j + 1 < n; ++j) length += (p[j + 1] - p[j]).norm();
  return length;
}

// Walks the polyline forward by arc length; the arc only ever grows.
class PolylineCursor {
 public:
  PolylineCursor(const Vec3* p, const double* lengths, std::size_t n)
      : p_(p), lengths_(lengths), last_(n - 2), length_(lengths[0]) {}

  Vec3 point_at(double s) {
    while (segment_ < last_ && s > start_ + length_) advance();
    if (length_ == 0) return p_[segment_];
    const double t = std::clamp((s - start_) / length_, 0.0, 1.0);
    return p_[segment_] + t * (p_[segment_ + 1] - p_[segment_]);
  }
  [[nodiscard]] double segment_end() const { return start_ + length_; }
  [[nodiscard]] double segment_length() const { return length_; }
  [[nodiscard]] Vec3 segment_vector() const { return p_[segment_ + 1] - p_[segment_]; }

 private:
  void advance() {
    start_ += length_;
    ++segment_;
    length_ = lengths_[segment_];
  }

  const Vec3* p_;
  const double* lengths_;
  std::size_t segment_ = 0;
  std::size_t last_;
  double start_ = 0;
  double length_;
};

// Sums |v_k|^2 and |v_k - v_{k-1}|^2 over runs of equal velocities.
struct VelocityRuns {
  double sum_v2 = 0;
  double sum_dv2 = 0;
  Vec3 previous = Vec3::Zero();
  bool has_previous = false;

  void add(const Vec3& v, std::size_t count) {
    sum_v2 += static_cast<double>(count) * v.squaredNorm();
    if (has_previous) sum_dv2 += (v - previous).squaredNorm();  // a_1 = 0: the first run has no predecessor
    previous = v;
    has_previous = true;
  }
};

}  // namespace

double PaperEnergy::energy_j(const Vec3* p, std::size_t n) const {
  if (n < 2) return 0;
  std::vector<double> lengths(n - 1);
  double length = 0;
  for (std::size_t j = 0; j + 1 < n; ++j) length += lengths[j] = (p[j + 1] - p[j]).norm();
  return energy_j(p, lengths.data(), n, length);
}

double PaperEnergy::energy_j(const Vec3* p, const double* segment_lengths, std::size_t n, double length) const {
  if (n < 2 || length == 0) return 0;
  if (!std::isfinite(length)) return std::numeric_limits<double>::infinity();  // no sample count to loop to
  const double dt = params_.dt_s;
  const double step = speed_ * dt;  // arc length between samples
  const std::size_t samples = ceil_count(length / step);

  // Segment by segment: samples k..last lie on segment j. Chord k starts at
  // the previous sample, which may lie on an earlier segment (the corner
  // chord); chords k+1..last lie inside the segment and share its velocity.
  VelocityRuns runs;
  Vec3 previous_point = p[0];
  std::size_t k = 1;  // the next sample; sample `samples` is the goal itself
  double seg_start = 0;
  for (std::size_t j = 0; j + 1 < n && k < samples; ++j) {
    const double seg_length = segment_lengths[j];
    const double seg_end = seg_start + seg_length;
    if (seg_length > 0 && static_cast<double>(k) * step <= seg_end) {
      const Vec3 d = p[j + 1] - p[j];
      const auto point_at = [&](std::size_t i) {
        return Vec3(p[j] + std::clamp((static_cast<double>(i) * step - seg_start) / seg_length, 0.0, 1.0) * d);
      };
      const std::size_t last = std::max(k, std::min(samples - 1, floor_count(seg_end / step)));
      const Vec3 first_point = point_at(k);
      runs.add((first_point - previous_point) / dt, 1);
      if (last > k) runs.add(d * (step / seg_length / dt), last - k);
      previous_point = last > k ? point_at(last) : first_point;
      k = last + 1;
    }
    seg_start = seg_end;
  }
  runs.add((p[n - 1] - previous_point) / dt, 1);  // the last, shorter chord ends at the goal
  return dt * (static_cast<double>(samples) * params_.p_hover_w + params_.alpha * runs.sum_v2 +
               params_.beta * runs.sum_dv2 / (dt * dt));
}

template <class Visit>
void PaperEnergy::for_each_sample(const Path& path, Visit&& visit) const {
  const std::size_t n = path.size();
  if (n < 2) return;
  std::vector<double> lengths(n - 1);
  for (std::size_t j = 0; j + 1 < n; ++j) lengths[j] = (path[j + 1] - path[j]).norm();
  const double length = path_length(path.data(), n);
  if (length == 0) return;
  const double dt = params_.dt_s;
  const auto samples = static_cast<std::size_t>(std::ceil(length / (speed_ * dt)));
  PolylineCursor cursor(path.data(), lengths.data(), n);
  Vec3 previous_point = path[0];
  Vec3 previous_v = Vec3::Zero();
  for (std::size_t k = 1; k <= samples; ++k) {
    const double s = std::min(static_cast<double>(k) * speed_ * dt, length);
    const Vec3 point = k == samples ? path[n - 1] : cursor.point_at(s);
    const Vec3 v = (point - previous_point) / dt;
    const Vec3 a = k >= 2 ? Vec3((v - previous_v) / dt) : Vec3::Zero();
    visit(k, params_.p_hover_w + params_.alpha * v.squaredNorm() + params_.beta * a.squaredNorm());
    previous_point = point;
    previous_v = v;
  }
}

std::vector<std::pair<double, double>> PaperEnergy::power_profile(const Path& path, std::size_t max_points) const {
  std::vector<std::pair<double, double>> out;
  const double length = path.size() < 2 ? 0 : path_length(path.data(), path.size());
  const double samples = std::ceil(length / (speed_ * params_.dt_s));
  const double cruise = params_.p_hover_w + params_.alpha * speed_ * speed_;
  if (samples > 100.0 * static_cast<double>(max_points)) {
    double s = 0;
    for (std::size_t j = 0; j + 1 < path.size() && out.size() < max_points; ++j) {
      out.emplace_back(s / speed_, cruise);
      s += (path[j + 1] - path[j]).norm();
      out.emplace_back(s / speed_, cruise);
    }
    return out;
  }
  const auto stride = static_cast<std::size_t>(std::max(1.0, std::ceil(samples / static_cast<double>(max_points))));
  for_each_sample(path, [&](std::size_t k, double power) {
    if (k % stride == 0 || std::abs(power - cruise) > 1e-9 * cruise)
      out.emplace_back(static_cast<double>(k) * params_.dt_s, power);
  });
  return out;
}

double PaperEnergy::energy_j_sampled(const Path& path) const {
  double energy = 0;
  for_each_sample(path, [&](std::size_t, double power) { energy += power * params_.dt_s; });
  return energy;
}

}  // namespace uavplan::cost
