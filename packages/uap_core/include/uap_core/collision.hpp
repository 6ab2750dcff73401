// Collision queries with FCL: box vs box, and one box against all obstacles of a time step through
// a broadphase manager. FCL stays behind this header (pimpl).
#pragma once

#include "uap_core/geometry.hpp"

#include <memory>
#include <vector>

namespace uap::core {

/// Do two oriented boxes overlap (touching counts)? FCL narrowphase.
[[nodiscard]] bool boxes_overlap(const OrientedBox& a, const OrientedBox& b);

/// The obstacles of one time step in an FCL broadphase manager (dynamic AABB tree).
class ObstacleBroadphase {
 public:
  ObstacleBroadphase();
  ~ObstacleBroadphase();
  ObstacleBroadphase(ObstacleBroadphase&&) noexcept;
  ObstacleBroadphase& operator=(ObstacleBroadphase&&) noexcept;
  ObstacleBroadphase(const ObstacleBroadphase&) = delete;
  ObstacleBroadphase& operator=(const ObstacleBroadphase&) = delete;

  /// Replaces the obstacle set (ids are the caller's, e.g. CommonRoad obstacle ids).
  void set_obstacles(const std::vector<int>& ids, const std::vector<OrientedBox>& boxes);
  [[nodiscard]] std::size_t size() const;
  /// True when `box` overlaps any obstacle; allocation-free after the first call.
  [[nodiscard]] bool collides(const OrientedBox& box) const;
  /// Ids of every obstacle `box` overlaps, ascending.
  [[nodiscard]] std::vector<int> colliding_ids(const OrientedBox& box) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace uap::core
