#pragma once
// The random segments of the clearance tests, shared with the FCL study
// (bench/fcl_gjk_study.cpp), so that both speak of the same 10^7 segments:
// mostly near a cylinder centred on the origin, with degenerate cases mixed
// in: zero length, vertical, horizontal at the top, and one in 1,000 with
// coordinates up to 10^5 m.
#include <random>

#include "uavplan/geometry/vec.hpp"

namespace uavplan::test {

class ClearanceSegments {
 public:
  explicit ClearanceSegments(double top_z) : top_z_(top_z) {}

  /// The i-th segment (call with i = 0, 1, 2, ... in order).
  void next(long i, Vec3& a, Vec3& b) {
    const double scale = far(i) ? 1e5 : 6.0;
    a = Vec3(scale * (2 * unit_(rng_) - 1), scale * (2 * unit_(rng_) - 1), scale * (2 * unit_(rng_) - 1) + 2);
    b = Vec3(scale * (2 * unit_(rng_) - 1), scale * (2 * unit_(rng_) - 1), scale * (2 * unit_(rng_) - 1) + 2);
    switch (i % 7) {
      case 0:
        b = a;
        break;
      case 1:
        b.x() = a.x(), b.y() = a.y();
        break;
      case 2:
        a.z() = b.z() = top_z_;
        break;
      default:
        break;
    }
  }
  /// Whether the i-th segment is one of the 10^5 m ones.
  static bool far(long i) { return i % 1000 == 0; }

 private:
  std::mt19937_64 rng_{20261213};
  std::uniform_real_distribution<double> unit_{0, 1};
  double top_z_;
};

}  // namespace uavplan::test
