// Collision queries with FCL. Boxes are 2-D: FCL boxes with a thin z extent, all at z = 0, so the
// narrowphase answers the planar question.
#include "uap_core/collision.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/detail/primitive_shape_algorithm/box_box.h>

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace uap::core {

namespace {

constexpr double kThinZ = 0.1;  // [m] any positive height works: every box sits at z = 0

fcl::Transform3d to_transform(const OrientedBox& b) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.linear() = Eigen::AngleAxisd(b.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  tf.translation() = Eigen::Vector3d(b.center.x(), b.center.y(), 0.0);
  return tf;
}

/// A reusable FCL object for a query box: resized and moved in place, so queries do not allocate.
struct QueryBox {
  std::shared_ptr<fcl::Boxd> shape = std::make_shared<fcl::Boxd>(1.0, 1.0, kThinZ);
  fcl::CollisionObjectd object{shape};

  void set(const OrientedBox& b) {
    shape->side = Eigen::Vector3d(b.length, b.width, kThinZ);
    shape->computeLocalAABB();
    object.setTransform(to_transform(b));
    object.computeAABB();
  }
};

struct QueryData {
  QueryData() { contacts.reserve(8); }
  // FCL's box-box narrowphase (what fcl::collide runs for two boxes) with a reused contact buffer:
  // fcl::collide itself fills a fresh std::vector on every overlapping pair.
  std::vector<fcl::ContactPoint<double>> contacts;
  bool stop_at_first = true;
  bool hit = false;
  std::vector<int>* ids_out = nullptr;
};

bool on_pair(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* cdata) {
  auto* q = static_cast<QueryData*>(cdata);
  const auto* b1 = static_cast<const fcl::Boxd*>(o1->collisionGeometry().get());
  const auto* b2 = static_cast<const fcl::Boxd*>(o2->collisionGeometry().get());
  q->contacts.clear();
  Eigen::Vector3d normal;
  double depth = 0.0;
  int code = 0;
  fcl::detail::boxBox2(b1->side, o1->getTransform(), b2->side, o2->getTransform(), normal, &depth, &code, 4,
                       q->contacts);
  if (code == 0) return false;
  q->hit = true;
  if (q->ids_out != nullptr) {
    // The obstacle is whichever object carries an id (the query object carries none).
    for (const auto* o : {o1, o2}) {
      if (o->getUserData() != nullptr) {
        q->ids_out->push_back(static_cast<int>(reinterpret_cast<std::intptr_t>(o->getUserData()) - 1));
      }
    }
  }
  return q->stop_at_first;  // true stops the broadphase traversal
}

void check_box(const OrientedBox& b, const char* what) {
  if (!b.center.allFinite() || !std::isfinite(b.yaw) || !(b.length >= 0.0) || !(b.width >= 0.0) ||
      !std::isfinite(b.length) || !std::isfinite(b.width)) {
    throw std::invalid_argument(std::string(what) + ": the box is not finite or has a negative size");
  }
}

}  // namespace

bool boxes_overlap(const OrientedBox& a, const OrientedBox& b) {
  // Thread-local objects keep this allocation-free after the first call on a thread.
  check_box(a, "boxes_overlap");
  check_box(b, "boxes_overlap");
  thread_local QueryBox qa;
  thread_local QueryBox qb;
  const fcl::CollisionRequestd request;  // one contact, no contact details: a yes/no answer
  fcl::CollisionResultd result;
  qa.set(a);
  qb.set(b);
  return fcl::collide(&qa.object, &qb.object, request, result) > 0;
}

namespace {

/// Does an edge normal of p separate p and q by more than the tolerance?
bool separated_by_edges_of(std::span<const Vec2> p, std::span<const Vec2> q, double tolerance) {
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 e = p[(i + 1) % n] - p[i];
    if (e.squaredNorm() < 1e-12) continue;
    const Vec2 normal(-e.y(), e.x());
    double pmin = 1e300, pmax = -1e300, qmin = 1e300, qmax = -1e300;
    for (const auto& v : p) {
      pmin = std::min(pmin, normal.dot(v));
      pmax = std::max(pmax, normal.dot(v));
    }
    for (const auto& v : q) {
      qmin = std::min(qmin, normal.dot(v));
      qmax = std::max(qmax, normal.dot(v));
    }
    const double tol = tolerance * normal.norm();
    if (pmax < qmin - tol || qmax < pmin - tol) return true;
  }
  return false;
}

}  // namespace

bool convex_polygons_overlap(std::span<const Vec2> a, std::span<const Vec2> b, double tolerance) {
  return !separated_by_edges_of(a, b, tolerance) && !separated_by_edges_of(b, a, tolerance);
}

struct ObstacleBroadphase::Impl {
  std::vector<int> ids;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  fcl::DynamicAABBTreeCollisionManagerd manager;
  // The query side, mutable so that const queries reuse it (an ObstacleBroadphase is not meant to be
  // queried from two threads at once).
  mutable QueryBox query;
  mutable QueryData data;
};

ObstacleBroadphase::ObstacleBroadphase() : impl_(std::make_unique<Impl>()) {}
ObstacleBroadphase::~ObstacleBroadphase() = default;
ObstacleBroadphase::ObstacleBroadphase(ObstacleBroadphase&&) noexcept = default;
ObstacleBroadphase& ObstacleBroadphase::operator=(ObstacleBroadphase&&) noexcept = default;

void ObstacleBroadphase::set_obstacles(const std::vector<int>& ids, const std::vector<OrientedBox>& boxes) {
  if (ids.size() != boxes.size()) {
    throw std::invalid_argument("ObstacleBroadphase::set_obstacles: " + std::to_string(ids.size()) + " ids but " +
                                std::to_string(boxes.size()) + " boxes");
  }
  Impl& m = *impl_;
  m.manager.clear();
  m.objects.clear();
  m.ids = ids;
  std::vector<fcl::CollisionObjectd*> raw;
  raw.reserve(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    check_box(boxes[i], "ObstacleBroadphase::set_obstacles");
    auto shape = std::make_shared<fcl::Boxd>(boxes[i].length, boxes[i].width, kThinZ);
    auto obj = std::make_unique<fcl::CollisionObjectd>(shape, to_transform(boxes[i]));
    obj->computeAABB();
    // user data = index + 1, so that the query object (null user data) is told apart
    obj->setUserData(reinterpret_cast<void*>(static_cast<std::intptr_t>(i + 1)));
    raw.push_back(obj.get());
    m.objects.push_back(std::move(obj));
  }
  if (!raw.empty()) m.manager.registerObjects(raw);
  m.manager.setup();
}

std::size_t ObstacleBroadphase::size() const { return impl_->objects.size(); }

bool ObstacleBroadphase::collides(const OrientedBox& box) const {
  Impl& m = *impl_;
  if (m.objects.empty()) return false;
  m.query.set(box);
  m.data.hit = false;
  m.data.stop_at_first = true;
  m.data.ids_out = nullptr;
  m.manager.collide(&m.query.object, &m.data, on_pair);
  return m.data.hit;
}

std::vector<int> ObstacleBroadphase::colliding_ids(const OrientedBox& box) const {
  Impl& m = *impl_;
  std::vector<int> idx;
  if (m.objects.empty()) return idx;
  m.query.set(box);
  m.data.hit = false;
  m.data.stop_at_first = false;
  m.data.ids_out = &idx;
  m.manager.collide(&m.query.object, &m.data, on_pair);
  m.data.ids_out = nullptr;
  std::vector<int> out;
  out.reserve(idx.size());
  for (const int i : idx) out.push_back(m.ids[static_cast<std::size_t>(i)]);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace uap::core
