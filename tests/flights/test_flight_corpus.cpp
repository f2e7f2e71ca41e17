// The model of ArduCopter's flight against every SITL flight of the corpus
// (tests/data/flights; UAVPLAN_FLIGHTS names other folders laid out like
// it): one test per bar of cost-model.md 4f, each over the whole corpus,
// every flight's figure printed, every miss named.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "flight_corpus.hpp"

namespace uavplan::flights {
namespace {

// The bars (cost-model.md 4f, issue 26).
constexpr double kTimeBar = 0.05;       // start-to-goal time, relative
constexpr double kWaypointBarS = 0.5;   // each waypoint's passing time
constexpr double kPathBarM = 0.10;      // the flown path, still air
constexpr double kPathBarWindM = 0.25;  // in wind

const std::map<std::string, Comparison>& corpus() {
  static const std::map<std::string, Comparison> all = [] {
    std::map<std::string, Comparison> out;
    for (const std::string& folder : flight_folders(UAVPLAN_FLIGHT_DATA)) {
      const Flight f = load_flight(folder);
      out.emplace(f.name, compare(f, sitl_airframe(f)));
    }
    return out;
  }();
  return all;
}

TEST(FlightCorpus, HasFlights) { EXPECT_GE(corpus().size(), 1u); }

TEST(FlightCorpus, StartToGoalTimeWithinFivePercent) {
  for (const auto& [name, c] : corpus()) {
    const double error = c.model_time_s / c.flown_time_s - 1;
    std::printf("%-28s model %8.2f s flown %8.2f s (%+.1f %%)\n", name.c_str(), c.model_time_s, c.flown_time_s,
                100 * error);
    EXPECT_LE(std::abs(error), kTimeBar) << name;
  }
}

TEST(FlightCorpus, EachWaypointPassedWithinHalfASecond) {
  for (const auto& [name, c] : corpus()) {
    std::printf("%-28s worst waypoint %zu off by %.2f s\n", name.c_str(), c.worst_waypoint, c.worst_waypoint_dt_s);
    EXPECT_LE(c.worst_waypoint_dt_s, kWaypointBarS) << name << ", waypoint " << c.worst_waypoint;
  }
}

TEST(FlightCorpus, FlownPathWithinTenCentimetres) {
  for (const auto& [name, c] : corpus()) {
    const double bar = c.windy ? kPathBarWindM : kPathBarM;
    std::printf("%-28s path within %.3f m horizontally, %.3f m vertically (bar %.2f)\n", name.c_str(), c.horizontal_m,
                c.vertical_m, bar);
    EXPECT_LE(c.horizontal_m, bar) << name << " at t = " << c.at_t << " s";
    EXPECT_LE(c.vertical_m, bar) << name;
  }
}

}  // namespace
}  // namespace uavplan::flights
