// BucketedKeys answers exactly what std::lower_bound / upper_bound do.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "uavplan/geometry/bucketed_keys.hpp"

using uavplan::geometry::BucketedKeys;

namespace {

void expect_same_as_std(std::vector<double> keys, const std::vector<double>& queries) {
  std::sort(keys.begin(), keys.end());
  const BucketedKeys index(keys);
  for (const double x : queries) {
    const auto lower = static_cast<std::size_t>(std::lower_bound(keys.begin(), keys.end(), x) - keys.begin());
    const auto upper = static_cast<std::size_t>(std::upper_bound(keys.begin(), keys.end(), x) - keys.begin());
    ASSERT_EQ(index.lower_bound(x), lower) << "x = " << x;
    ASSERT_EQ(index.upper_bound(x), upper) << "x = " << x;
  }
}

std::vector<double> queries_around(const std::vector<double>& keys, std::mt19937_64& rng) {
  std::vector<double> q{-1e300, 1e300, -1e9, 1e9};
  std::uniform_real_distribution<double> u(-1, 1);
  for (const double k : keys) q.insert(q.end(), {k, std::nextafter(k, -1e300), std::nextafter(k, 1e300), k + u(rng)});
  return q;
}

}  // namespace

TEST(BucketedKeys, EmptyAndSingleKey) {
  EXPECT_EQ(BucketedKeys().lower_bound(3), 0u);
  EXPECT_EQ(BucketedKeys().upper_bound(3), 0u);
  std::mt19937_64 rng(1);
  expect_same_as_std({2.5}, queries_around({2.5}, rng));
  expect_same_as_std({2.5, 2.5, 2.5}, queries_around({2.5}, rng));
}

TEST(BucketedKeys, UniformClusteredAndDuplicateKeys) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> keys;
    const int n = 1 + trial * 3;
    for (int i = 0; i < n; ++i) {
      switch (trial % 4) {
        case 0:
          keys.push_back(2000 * u(rng) - 1000);
          break;  // uniform
        case 1:
          keys.push_back(static_cast<double>(i % 6) * 7.25);
          break;  // orchard columns
        case 2:
          keys.push_back(i == n - 1 ? 1e6 : u(rng));
          break;  // all but one in one bucket
        default:
          keys.push_back(std::floor(10 * u(rng)) - 5);
          break;  // many duplicates
      }
    }
    expect_same_as_std(keys, queries_around(keys, rng));
  }
}
