#include "uavplan/world/fcl_clearance.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "uavplan/io/number_text.hpp"

namespace uavplan::world {

struct FclClearance::Scene {
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> cylinders;
  fcl::DynamicAABBTreeCollisionManagerd manager;
};

namespace {

struct Query {
  fcl::DistanceRequestd request;
  double min_distance = std::numeric_limits<double>::infinity();
};

// The broadphase calls this for each cylinder whose box is nearer than
// `dist`; returning true ends the query (an overlap cannot get smaller
// in unsigned mode).
bool narrow_phase(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data, double& dist) {
  auto& query = *static_cast<Query*>(data);
  fcl::DistanceResultd result;
  fcl::distance(a, b, query.request, result);
  query.min_distance = std::min(query.min_distance, result.min_distance);
  dist = query.min_distance;
  return dist <= 0;
}

std::unique_ptr<fcl::CollisionObjectd> cylinder_object(const Cylinder& c) {
  fcl::Transform3d pose = fcl::Transform3d::Identity();
  pose.translation() = Vec3(c.center.x(), c.center.y(), c.base_z + 0.5 * c.height);
  auto object = std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::Cylinderd>(c.radius, c.height), pose);
  object->computeAABB();
  return object;
}

// The capsule of radius r around a -> b; a sphere when a == b.
fcl::CollisionObjectd segment_object(const Vec3& a, const Vec3& b, double r) {
  fcl::Transform3d pose = fcl::Transform3d::Identity();
  pose.translation() = 0.5 * (a + b);
  const double length = (b - a).norm();
  if (length < 1e-12) {
    fcl::CollisionObjectd sphere(std::make_shared<fcl::Sphered>(r), pose);
    sphere.computeAABB();
    return sphere;
  }
  pose.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), (b - a) / length).toRotationMatrix();
  fcl::CollisionObjectd capsule(std::make_shared<fcl::Capsuled>(r, length), pose);
  capsule.computeAABB();
  return capsule;
}

}  // namespace

FclClearance::FclClearance(const World& world, double safety_radius_m)
    : scene_(std::make_unique<Scene>()), safety_radius_(safety_radius_m) {
  std::vector<fcl::CollisionObjectd*> objects;
  for (const Cylinder& c : world.obstacles) {
    scene_->cylinders.push_back(cylinder_object(c));
    objects.push_back(scene_->cylinders.back().get());
  }
  scene_->manager.registerObjects(objects);
  scene_->manager.setup();
}

FclClearance::~FclClearance() = default;

FclAnswer FclClearance::query(const Path& path) const {
  FclAnswer answer;
  answer.min_gap_m = std::numeric_limits<double>::infinity();
  if (scene_->cylinders.empty()) return answer;
  Query query;
  query.request.gjk_solver_type = fcl::GST_INDEP;  // not libccd: see the header
  query.request.enable_signed_distance = false;
  for (std::size_t j = 0; j + 1 < path.size(); ++j) {
    fcl::CollisionObjectd segment = segment_object(path[j], path[j + 1], std::max(safety_radius_, 1e-9));
    scene_->manager.distance(&segment, &query, narrow_phase);
    if (query.min_distance <= 0) {
      answer.collision_free = false;
      answer.min_gap_m = 0;
      return answer;
    }
  }
  answer.min_gap_m = query.min_distance;
  return answer;
}

CheckedClearance cross_checked(const FclClearance& fcl, const ClearanceChecker& exact, const Path& path) {
  const FclAnswer theirs = fcl.query(path);
  const bool exact_free = exact.collision_free(path);
  const double exact_clearance = exact.min_clearance_m(path);
  CheckedClearance checked;
  checked.collision_free = theirs.collision_free && exact_free;
  checked.min_clearance_m = std::min(theirs.collision_free ? theirs.min_gap_m : 0.0, exact_clearance);
  if (theirs.collision_free != exact_free) {
    checked.agree = false;
    checked.disagreement = std::string("FCL says the path ") + (theirs.collision_free ? "is clear" : "touches a tree") +
                           ", the closed form that it " + (exact_free ? "is clear" : "touches one") + " (clearance " +
                           io::number_text(exact_clearance) + " m)";
  } else if (exact_free && std::isfinite(exact_clearance) &&
             std::abs(theirs.min_gap_m - exact_clearance) >
                 kFclGapTolerance * std::max(1.0, std::abs(exact_clearance))) {
    checked.agree = false;
    checked.disagreement = "FCL gives a clearance of " + io::number_text(theirs.min_gap_m) + " m, the closed form " +
                           io::number_text(exact_clearance) + " m";
  }
  return checked;
}

}  // namespace uavplan::world
