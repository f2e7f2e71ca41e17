#include "uavplan/world/clearance.hpp"

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <optional>

namespace uavplan::world {

struct ClearanceChecker::Scene {
  struct Body {
    std::shared_ptr<fcl::CollisionGeometryd> geometry;
    fcl::Transform3d pose;
    Vec2 center;
    double radius = 0;
  };
  std::vector<Body> cylinders;
  double safety_radius = 0;

  // The capsule around segment a -> b (a sphere when a == b), as FCL wants
  // it: centred at the origin along z, then placed.
  struct Capsule {
    std::shared_ptr<fcl::CollisionGeometryd> geometry;
    fcl::Transform3d pose;
  };
  [[nodiscard]] Capsule capsule(const Vec3& a, const Vec3& b) const {
    const Vec3 d = b - a;
    const double length = d.norm();
    Capsule c;
    c.pose = fcl::Transform3d::Identity();
    c.pose.translation() = 0.5 * (a + b);
    if (length > 1e-12) {
      c.geometry = std::make_shared<fcl::Capsuled>(safety_radius, length);
      c.pose.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), d / length).toRotationMatrix();
    } else {
      c.geometry = std::make_shared<fcl::Sphered>(safety_radius);
    }
    return c;
  }
};

namespace {

// 2-D distance from a point to a segment: the cheap test that spares FCL
// every pair that cannot touch.
double distance_xy(const Vec3& a, const Vec3& b, const Vec2& c) {
  const Vec2 a2 = a.head<2>(), ab = b.head<2>() - a2;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((c - a2).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a2 + t * ab - c).norm();
}

}  // namespace

ClearanceChecker::ClearanceChecker(const World& world, double safety_radius_m) : scene_(std::make_unique<Scene>()) {
  scene_->safety_radius = safety_radius_m;
  for (const Cylinder& c : world.obstacles) {
    Scene::Body body;
    body.geometry = std::make_shared<fcl::Cylinderd>(c.radius, c.height);
    body.pose = fcl::Transform3d::Identity();
    body.pose.translation() = Vec3(c.center.x(), c.center.y(), c.base_z + 0.5 * c.height);
    body.center = c.center;
    body.radius = c.radius;
    scene_->cylinders.push_back(std::move(body));
  }
}

ClearanceChecker::~ClearanceChecker() = default;
ClearanceChecker::ClearanceChecker(ClearanceChecker&&) noexcept = default;
ClearanceChecker& ClearanceChecker::operator=(ClearanceChecker&&) noexcept = default;

bool ClearanceChecker::collision_free(const Path& path) const {
  const double margin = scene_->safety_radius + 1e-6;
  for (std::size_t j = 0; j + 1 < path.size(); ++j) {
    const Vec3 &a = path[j], &b = path[j + 1];
    std::optional<Scene::Capsule> capsule;
    for (const Scene::Body& body : scene_->cylinders) {
      if (distance_xy(a, b, body.center) > body.radius + margin) continue;
      if (!capsule) capsule = scene_->capsule(a, b);
      fcl::CollisionRequestd request;
      fcl::CollisionResultd result;
      fcl::collide(capsule->geometry.get(), capsule->pose, body.geometry.get(), body.pose, request, result);
      if (result.isCollision()) return false;
    }
  }
  return true;
}

double ClearanceChecker::min_clearance_m(const Path& path) const {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j + 1 < path.size(); ++j) {
    const Scene::Capsule capsule = scene_->capsule(path[j], path[j + 1]);
    for (const Scene::Body& body : scene_->cylinders) {
      fcl::DistanceRequestd request;
      request.enable_signed_distance = true;
      fcl::DistanceResultd result;
      fcl::distance(capsule.geometry.get(), capsule.pose, body.geometry.get(), body.pose, request, result);
      best = std::min(best, result.min_distance);
    }
  }
  return best;
}

}  // namespace uavplan::world
