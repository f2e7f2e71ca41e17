// uavplan_fcl_study: does FCL 0.7 answer the clearance of cost-model.md
// section 6 robustly, with its own GJK (GST_INDEP) or with libccd
// (GST_LIBCCD)? Issue 18 asks before FCL may answer clearance queries.
//
// Each solver runs in a child process of its own, so an abort (libccd's
// assertions) is counted, not fatal. The segments are the stream of
// Clearance.RandomSegmentsMatchAnIndependentBoundAndNeverAbort (same seed,
// same degenerate cases), plus the segment of examples/enu-field.yaml that
// aborted libccd's EPA. Each answer is compared with the closed form of
// world/clearance.hpp, which the unit test bounds independently.
//
// usage: uavplan_fcl_study [SEGMENTS]   (default 10^7)
#include <fcl/narrowphase/distance.h>
#include <sys/wait.h>
#include <unistd.h>
#include <csignal>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "clearance_segments.hpp"
#include "uavplan/mission/mission_loader.hpp"
#include "uavplan/world/clearance.hpp"
#include "uavplan/world/fcl_clearance.hpp"

using uavplan::Vec3;
using uavplan::world::Cylinder;

namespace {

constexpr double kSafetyRadius = 0.5;

Cylinder test_cylinder() {
  Cylinder c;
  c.id = "k";
  c.center = {0, 0};
  c.radius = 1.5;
  c.base_z = -1;
  c.height = 6;
  return c;
}

struct Solver {
  const char* name;
  fcl::GJKSolverType type;
  bool signed_distance;  // false: FCL answers -1 for any overlap
};

double fcl_clearance(const Cylinder& c, const Vec3& a, const Vec3& b, const Solver& solver) {
  const fcl::Cylinderd cylinder(c.radius, c.height);
  fcl::Transform3d cylinder_pose = fcl::Transform3d::Identity();
  cylinder_pose.translation() = Vec3(c.center.x(), c.center.y(), c.base_z + 0.5 * c.height);
  fcl::DistanceRequestd request;
  request.gjk_solver_type = solver.type;
  request.enable_signed_distance = solver.signed_distance;
  fcl::DistanceResultd result;
  fcl::Transform3d pose = fcl::Transform3d::Identity();
  pose.translation() = 0.5 * (a + b);
  const double length = (b - a).norm();
  if (length < 1e-12) {
    const fcl::Sphered sphere(kSafetyRadius);
    fcl::distance(&sphere, pose, &cylinder, cylinder_pose, request, result);
  } else {
    pose.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), (b - a) / length).toRotationMatrix();
    const fcl::Capsuled capsule(kSafetyRadius, length);
    fcl::distance(&capsule, pose, &cylinder, cylinder_pose, request, result);
  }
  return result.min_distance;
}

struct Tally {
  long done = 0;
  long non_finite = 0;
  long verdict_differs = 0;    // FCL and the closed form disagree on "touches"
  long verdict_near_zero = 0;  // ... of which within 1 mm of touching
  long apart_compared = 0;
  double apart_max_error = 0;       // apart by > 5 cm: |FCL - closed form| / max(1, closed form)
  long apart_over_tolerance = 0;    // ... above the service's cross-check tolerance
  double apart_max_error_near = 0;  // ... of the segments within 6 m (not the 1e5 m ones)
  double touching_max_error = 0;
  double fcl_s = 0, closed_s = 0;
};

void compare(const Cylinder& c, const Vec3& a, const Vec3& b, const Solver& solver, Tally& t, bool far = false) {
  const auto t0 = std::chrono::steady_clock::now();
  const double ours = uavplan::world::segment_signed_distance(c, a, b) - kSafetyRadius;
  const auto t1 = std::chrono::steady_clock::now();
  const double theirs = fcl_clearance(c, a, b, solver);
  const auto t2 = std::chrono::steady_clock::now();
  t.closed_s += std::chrono::duration<double>(t1 - t0).count();
  t.fcl_s += std::chrono::duration<double>(t2 - t1).count();
  ++t.done;
  if (!std::isfinite(theirs)) {
    ++t.non_finite;
    return;
  }
  if ((ours <= 0) != (theirs <= 0)) {
    ++t.verdict_differs;
    if (std::abs(ours) < 1e-3) ++t.verdict_near_zero;
  }
  const double error = std::abs(theirs - ours) / std::max(1.0, std::abs(ours));
  if (ours > 0.05) {
    ++t.apart_compared;
    t.apart_max_error = std::max(t.apart_max_error, error);
    if (error > uavplan::world::kFclGapTolerance) ++t.apart_over_tolerance;
    if (!far) t.apart_max_error_near = std::max(t.apart_max_error_near, error);
  } else if (solver.signed_distance && ours < 0 && theirs < 0) {
    t.touching_max_error = std::max(t.touching_max_error, error);
  }
}

// Which segment a child was at when it aborted (printed by its handler).
volatile long g_segment = -1;
Vec3 g_a, g_b;

void report_abort(int) {
  char line[256];
  const int n =
      g_segment < 0
          ? std::snprintf(line, sizeof line, "aborted on the enu-field segment\n")
          : std::snprintf(line, sizeof line, "aborted at segment %ld: (%.17g, %.17g, %.17g) -> (%.17g, %.17g, %.17g)\n",
                          static_cast<long>(g_segment), g_a.x(), g_a.y(), g_a.z(), g_b.x(), g_b.y(), g_b.z());
  if (n > 0) (void)!write(STDOUT_FILENO, line, static_cast<std::size_t>(n));
  _exit(134);
}

// Runs in the child: prints progress lines, then the tally.
int run_reproducer(const Solver& solver) {
  std::signal(SIGABRT, report_abort);
  Tally t;
  // The segment of examples/enu-field.yaml that aborted libccd's EPA
  // (Clearance.TheSegmentThatAbortedFclIsAnsweredExactly), against each of its obstacles.
  const auto field = uavplan::mission::load_mission_file(std::string(UAVPLAN_EXAMPLES) + "/enu-field.yaml");
  for (const auto& obstacle : field.world.obstacles)
    compare(obstacle, {37.75565993237466, 13.507791573546339, 2}, {38.387317093559176, 9.9074728619706, 2}, solver, t);
  std::printf("the enu-field segment: answered\n");
  std::fflush(stdout);
  return 0;
}

int run_stream(const Solver& solver, long segments) {
  std::signal(SIGABRT, report_abort);
  const Cylinder c = test_cylinder();
  Tally t;
  uavplan::test::ClearanceSegments stream(c.top_z());
  Vec3 a, b;
  for (long i = 0; i < segments; ++i) {
    stream.next(i, a, b);
    g_segment = i;
    g_a = a, g_b = b;
    compare(c, a, b, solver, t, uavplan::test::ClearanceSegments::far(i));
    if ((i + 1) % 1'000'000 == 0) {
      std::printf("progress %ld\n", i + 1);
      std::fflush(stdout);
    }
  }
  std::printf(
      "done %ld, non-finite %ld, verdict differs %ld (%ld within 1 mm), apart > 5 cm: %ld, max rel. error %.3g "
      "(%.3g without the 1e5 m segments), %ld above %.0e; "
      "both touching: max rel. error %.3g; %.0f ns a query (closed form %.0f ns)\n",
      t.done, t.non_finite, t.verdict_differs, t.verdict_near_zero, t.apart_compared, t.apart_max_error,
      t.apart_max_error_near, t.apart_over_tolerance, uavplan::world::kFclGapTolerance, t.touching_max_error,
      1e9 * t.fcl_s / double(t.done), 1e9 * t.closed_s / double(t.done));
  std::fflush(stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const long segments = argc > 1 ? std::strtol(argv[1], nullptr, 10) : 10'000'000;
  const Solver solvers[] = {{"GST_INDEP, signed", fcl::GST_INDEP, true},
                            {"GST_INDEP, unsigned", fcl::GST_INDEP, false},
                            {"GST_LIBCCD, signed", fcl::GST_LIBCCD, true},
                            {"GST_LIBCCD, unsigned", fcl::GST_LIBCCD, false}};
  for (const auto& solver : solvers) {
    std::printf("== %s, %ld segments\n", solver.name, segments);
    std::fflush(stdout);
    for (const bool stream : {false, true}) {
      const pid_t child = fork();
      if (child == 0) _exit(stream ? run_stream(solver, segments) : run_reproducer(solver));
      int status = 0;
      waitpid(child, &status, 0);
      if (WIFSIGNALED(status))
        std::printf("%s: ended by signal %d (%s)\n", solver.name, WTERMSIG(status), strsignal(WTERMSIG(status)));
      else if (WEXITSTATUS(status) != 0)
        std::printf("%s: aborted (exit %d)\n", solver.name, WEXITSTATUS(status));
      std::fflush(stdout);
    }
  }
  return 0;
}
