#pragma once
// lower_bound and upper_bound over sorted keys in O(1) expected time: a
// uniform bucket table over the keys' range gives the slice that holds the
// answer, and a binary search inside that slice finds it. Exact for any
// distribution of keys (clustered keys only make a slice longer).
#include <algorithm>
#include <cstddef>
#include <vector>

namespace uavplan::geometry {

class BucketedKeys {
 public:
  BucketedKeys() = default;
  /// `keys` must be sorted ascending and finite.
  explicit BucketedKeys(std::vector<double> keys) : keys_(std::move(keys)) {
    if (keys_.empty()) return;
    buckets_ = keys_.size();
    origin_ = keys_.front();
    const double range = keys_.back() - origin_;
    scale_ = range > 0 ? static_cast<double>(buckets_) / range : 0;
    // start_[b]: the first key whose bucket is b or later. bucket() is
    // monotone in the key, so the keys of bucket b are [start_[b], start_[b+1]).
    start_.assign(buckets_ + 1, keys_.size());
    for (std::size_t i = keys_.size(); i-- > 0;) start_[bucket(keys_[i])] = i;
    for (std::size_t b = buckets_; b-- > 0;) start_[b] = std::min(start_[b], start_[b + 1]);
  }

  [[nodiscard]] const std::vector<double>& keys() const { return keys_; }

  /// The first index whose key is >= x (std::lower_bound).
  [[nodiscard]] std::size_t lower_bound(double x) const {
    if (keys_.empty()) return 0;
    const std::size_t b = bucket(x);
    return static_cast<std::size_t>(std::lower_bound(slice_begin(b), slice_end(b), x) - keys_.begin());
  }
  /// The first index whose key is > x (std::upper_bound).
  [[nodiscard]] std::size_t upper_bound(double x) const {
    if (keys_.empty()) return 0;
    const std::size_t b = bucket(x);
    return static_cast<std::size_t>(std::upper_bound(slice_begin(b), slice_end(b), x) - keys_.begin());
  }

 private:
  // Every key below bucket b's slice is < any x of bucket b, every key past
  // it is > x: the answer for x lies in [start_[b], start_[b+1]].
  [[nodiscard]] std::size_t bucket(double x) const {
    const double t = (x - origin_) * scale_;
    if (!(t > 0)) return 0;  // below the range (or NaN)
    if (t >= static_cast<double>(buckets_ - 1)) return buckets_ - 1;
    return static_cast<std::size_t>(t);
  }
  [[nodiscard]] std::vector<double>::const_iterator slice_begin(std::size_t b) const {
    return keys_.begin() + static_cast<std::ptrdiff_t>(start_[b]);
  }
  [[nodiscard]] std::vector<double>::const_iterator slice_end(std::size_t b) const {
    return keys_.begin() + static_cast<std::ptrdiff_t>(start_[b + 1]);
  }

  std::vector<double> keys_;
  std::vector<std::size_t> start_;
  std::size_t buckets_ = 0;
  double origin_ = 0, scale_ = 0;
};

}  // namespace uavplan::geometry
