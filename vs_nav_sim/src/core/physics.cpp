#include "vs_nav_sim/physics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <BulletCollision/NarrowPhaseCollision/btRaycastCallback.h>
#include <btBulletCollisionCommon.h>

namespace vs_nav_sim {
namespace {

btVector3 bt(const Eigen::Vector3d& v) { return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z())); }

/// Closest hit along a ray through the BVH of the static mesh.
struct ClosestTriangleHit : public btTriangleRaycastCallback {
  ClosestTriangleHit(const btVector3& from, const btVector3& to) : btTriangleRaycastCallback(from, to) {}
  btScalar reportHit(const btVector3& /*normal*/, btScalar fraction, int /*part*/, int /*triangle*/) override {
    best = std::min(best, fraction);
    return fraction;  // shortens the ray for the remaining triangles
  }
  btScalar best = 1.0;
};

struct NearestContact : public btCollisionWorld::ContactResultCallback {
  explicit NearestContact(const btCollisionObject* mesh) : mesh_(mesh) {}
  btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper* w0, int, int index0,
                           const btCollisionObjectWrapper* w1, int, int index1) override {
    const double d = cp.getDistance();
    if (!found || d < distance) {
      found = true;
      distance = d;
      const bool mesh_is_0 = w0->getCollisionObject() == mesh_;
      const btVector3 p = mesh_is_0 ? cp.getPositionWorldOnA() : cp.getPositionWorldOnB();
      point = Eigen::Vector2d(p.x(), p.y());
      triangle = mesh_is_0 ? index0 : index1;
      (void)w1;
    }
    return 0;
  }
  const btCollisionObject* mesh_;
  bool found = false;
  double distance = 0.0;
  Eigen::Vector2d point{0, 0};
  int triangle = -1;
};

}  // namespace

std::string validate(const LaserModel& m) {
  std::ostringstream os;
  if (m.beams < 1 || m.beams > 100000) os << "beams must be in 1..100000 (got " << m.beams << "); ";
  if (!(m.angle_increment > 0) || !std::isfinite(m.angle_increment)) os << "angle_increment must be > 0; ";
  else if ((m.beams - 1) * m.angle_increment > 2 * M_PI + 1e-9) os << "beams * angle_increment exceeds 360 deg; ";
  if (!std::isfinite(m.angle_min)) os << "angle_min must be finite; ";
  if (!(m.range_min >= 0) || !(m.range_max > m.range_min) || !std::isfinite(m.range_max))
    os << "need 0 <= range_min < range_max < inf (got " << m.range_min << ", " << m.range_max << "); ";
  if (!(m.range_noise >= 0) || !std::isfinite(m.range_noise)) os << "range_noise must be >= 0; ";
  if (!(m.outlier_rate >= 0 && m.outlier_rate <= 1)) os << "outlier_rate must be in [0, 1]; ";
  return os.str();
}

struct PhysicsWorld::Impl {
  btTriangleMesh mesh;
  std::unique_ptr<btBvhTriangleMeshShape> mesh_shape;
  std::unique_ptr<btCylinderShapeZ> robot_shape;
  btCollisionObject mesh_object;
  btCollisionObject robot_object;
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  std::unique_ptr<btCollisionWorld> world;
  std::vector<int> triangle_owner;  // Bullet triangle index -> owner
  double robot_radius = 0.25, robot_height = 1.0;
  bool empty = true;
};

PhysicsWorld::PhysicsWorld(const SceneGeometry& geometry, double robot_radius, double robot_height)
    : impl_(std::make_unique<Impl>()), geometry_(geometry) {
  auto& I = *impl_;
  for (const auto& t : geometry.triangles) {
    if (!t.solid) continue;
    I.mesh.addTriangle(bt(t.v[0]), bt(t.v[1]), bt(t.v[2]), false);
    I.triangle_owner.push_back(t.owner);
  }
  I.empty = I.triangle_owner.empty();
  if (I.empty) {  // Bullet cannot build a BVH of nothing: one tiny far-away triangle
    I.mesh.addTriangle(btVector3(1e6, 1e6, -10), btVector3(1e6 + 0.01, 1e6, -10), btVector3(1e6, 1e6 + 0.01, -10));
    I.triangle_owner.push_back(-1);
  }
  // non-quantized BVH: measured ~10 % faster ray casts than the quantized one here
  I.mesh_shape = std::make_unique<btBvhTriangleMeshShape>(&I.mesh, false, true);
  I.mesh_shape->setMargin(0.0);
  I.mesh_object.setCollisionShape(I.mesh_shape.get());
  I.robot_radius = robot_radius;
  I.robot_height = robot_height;
  I.robot_shape = std::make_unique<btCylinderShapeZ>(btVector3(robot_radius, robot_radius, robot_height / 2));
  I.robot_shape->setMargin(std::min(0.01, robot_radius / 4));
  I.robot_object.setCollisionShape(I.robot_shape.get());
  I.world = std::make_unique<btCollisionWorld>(&I.dispatcher, &I.broadphase, &I.config);
  I.world->addCollisionObject(&I.mesh_object);
  I.world->addCollisionObject(&I.robot_object);
}

PhysicsWorld::~PhysicsWorld() {
  impl_->world->removeCollisionObject(&impl_->robot_object);
  impl_->world->removeCollisionObject(&impl_->mesh_object);
}

std::size_t PhysicsWorld::solidTriangles() const { return impl_->empty ? 0 : impl_->triangle_owner.size(); }

double PhysicsWorld::castRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double max_range) const {
  const btVector3 from = bt(origin), to = bt(origin + max_range * dir);
  ClosestTriangleHit cb(from, to);
  impl_->mesh_shape->performRaycast(&cb, from, to);
  return cb.best < 1.0 ? cb.best * max_range : std::numeric_limits<double>::infinity();
}

std::vector<float> PhysicsWorld::castScan(const Pose2D& robot, const LaserModel& m) const {
  std::vector<float> ranges(static_cast<std::size_t>(m.beams));
  const Pose2D laser = compose(robot, Pose2D{m.mount.x, m.mount.y, m.mount.yaw});
  const Eigen::Vector3d origin(laser.x, laser.y, m.mount.z);
  // Beams of a scan are coherent: most hit close to where their neighbour did. Casting a
  // ray only a little longer than the previous range first, and the rest of the way
  // only when that misses, gives the same closest hit (the first segment is searched
  // completely) while the BVH prunes far more: ~2x fewer triangle tests in a cluttered room.
  constexpr double kSlack = 0.3;  // m beyond the previous beam's range
  double prev = m.range_max;
  for (int i = 0; i < m.beams; ++i) {
    const double a = laser.theta + m.angle_min + i * m.angle_increment;
    const Eigen::Vector3d dir(std::cos(a), std::sin(a), 0.0);
    const double first = std::min(m.range_max, prev + kSlack);
    double r = castRay(origin, dir, first);
    if (!std::isfinite(r) && first < m.range_max) {
      const double rest = castRay(origin + first * dir, dir, m.range_max - first);
      r = first + rest;
    }
    prev = std::isfinite(r) ? r : m.range_max;
    if (!std::isfinite(r))
      ranges[i] = std::numeric_limits<float>::infinity();
    else if (r < m.range_min)
      ranges[i] = -std::numeric_limits<float>::infinity();
    else
      ranges[i] = static_cast<float>(r);
  }
  return ranges;
}

Contact PhysicsWorld::contact(const Pose2D& robot, double search) const {
  auto& I = *impl_;
  btTransform T;
  T.setIdentity();
  T.setOrigin(btVector3(robot.x, robot.y, I.robot_height / 2));
  I.robot_object.setWorldTransform(T);
  NearestContact cb(&I.mesh_object);
  cb.m_closestDistanceThreshold = btScalar(std::max(0.0, search));
  I.world->contactPairTest(&I.robot_object, &I.mesh_object, cb);
  Contact c;
  if (!cb.found) {
    c.distance = std::numeric_limits<double>::infinity();
    return c;
  }
  c.distance = cb.distance;
  c.hit = cb.distance <= 0.0;
  c.point = cb.point;
  if (cb.triangle >= 0 && cb.triangle < static_cast<int>(I.triangle_owner.size())) c.owner = I.triangle_owner[cb.triangle];
  return c;
}

double PhysicsWorld::clearance(const Pose2D& robot, double max) const {
  const Contact c = contact(robot, max);
  return std::min(max, c.distance);
}

void addLaserNoise(std::vector<float>& ranges, const LaserModel& m, std::mt19937_64& rng) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (auto& r : ranges) {
    // draw the same number of variates per beam whatever happens, so that one beam's
    // fate does not shift the noise of all the next ones
    const double g = gauss(rng), u = uni(rng), o = uni(rng);
    if (m.outlier_rate > 0 && u < m.outlier_rate) {
      r = static_cast<float>(m.range_min + o * (m.range_max - m.range_min));
      continue;
    }
    if (!std::isfinite(r)) continue;
    double noisy = r + m.range_noise * g;
    if (noisy > m.range_max) r = std::numeric_limits<float>::infinity();
    else if (noisy < m.range_min) r = -std::numeric_limits<float>::infinity();
    else r = static_cast<float>(noisy);
  }
}

}  // namespace vs_nav_sim
