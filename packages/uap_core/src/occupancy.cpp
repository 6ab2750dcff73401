// Occupancy with CGAL: lanelet polygons, the drivable area (exact union, Epeck), and the fast
// footprint-containment test answered from the union's boundary segments binned in a uniform grid.
#include "uap_core/occupancy.hpp"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace uap::core {

namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using Point = K::Point_2;
using Polygon = CGAL::Polygon_2<K>;
using Pwh = CGAL::Polygon_with_holes_2<K>;
using PolygonSet = CGAL::Polygon_set_2<K>;
// Exact predicates on plain doubles (static filters): the hot path's orientation tests.
using Ki = CGAL::Exact_predicates_inexact_constructions_kernel;
using PointI = Ki::Point_2;

int orient(const Vec2& a, const Vec2& b, const Vec2& c) {
  return static_cast<int>(CGAL::orientation(PointI(a.x(), a.y()), PointI(b.x(), b.y()), PointI(c.x(), c.y())));
}

Point to_point(const Vec2& v) { return {v.x(), v.y()}; }
Vec2 to_vec(const Point& p) { return {CGAL::to_double(p.x()), CGAL::to_double(p.y())}; }

/// Drops consecutive duplicates (also last == first).
std::vector<Point> clean(const Polygon2& p) {
  std::vector<Point> out;
  out.reserve(p.size());
  for (const Vec2& v : p) {
    const Point q = to_point(v);
    if (out.empty() || out.back() != q) out.push_back(q);
  }
  while (out.size() > 1 && out.front() == out.back()) out.pop_back();
  return out;
}

/// A simple, counter-clockwise CGAL polygon from a user polygon; throws when that is impossible.
Polygon simple_polygon(const Polygon2& p, const char* what) {
  for (const Vec2& v : p) {
    if (!v.allFinite()) throw std::invalid_argument(std::string(what) + ": a vertex is not finite");
  }
  const auto pts = clean(p);
  Polygon poly(pts.begin(), pts.end());
  if (poly.size() < 3 || !poly.is_simple() || poly.area() == 0) {
    throw std::invalid_argument(std::string(what) + ": the polygon (" + std::to_string(p.size()) +
                                " vertices) is not simple or has no area");
  }
  if (poly.orientation() == CGAL::CLOCKWISE) poly.reverse_orientation();
  return poly;
}

/// Adds the valid counter-clockwise pieces of a (possibly degenerate) small polygon: a quad
/// between two bound stations or a triangle. Bow-ties are split at their crossing point.
void add_piece(std::vector<Point> v, std::vector<Polygon>& out) {
  std::vector<Point> u;
  for (const Point& p : v) {
    if (u.empty() || u.back() != p) u.push_back(p);
  }
  while (u.size() > 1 && u.front() == u.back()) u.pop_back();
  auto push_triangle = [&out](const Point& a, const Point& b, const Point& c) {
    const auto o = CGAL::orientation(a, b, c);
    if (o == CGAL::COLLINEAR) return;
    Polygon t;
    t.push_back(a);
    if (o == CGAL::LEFT_TURN) {
      t.push_back(b);
      t.push_back(c);
    } else {
      t.push_back(c);
      t.push_back(b);
    }
    out.push_back(std::move(t));
  };
  if (u.size() == 3) {
    push_triangle(u[0], u[1], u[2]);
    return;
  }
  if (u.size() != 4) return;
  Polygon q(u.begin(), u.end());
  if (q.is_simple()) {
    if (q.area() == 0) return;
    if (q.orientation() == CGAL::CLOCKWISE) q.reverse_orientation();
    out.push_back(std::move(q));
    return;
  }
  // Bow-tie: edges (0,1) and (2,3) cross, or (1,2) and (3,0).
  for (int r = 0; r < 2; ++r) {
    const Point& a = u[r];
    const Point& b = u[r + 1];
    const Point& c = u[r + 2];
    const Point& d = u[(r + 3) % 4];
    const K::Segment_2 ab(a, b);
    const K::Segment_2 cd(c, d);
    const auto x = CGAL::intersection(ab, cd);
    if (!x) continue;
    if (const Point* xp = boost::get<Point>(&*x)) {
      push_triangle(*xp, b, c);
      push_triangle(*xp, d, a);
      return;
    }
  }
  // Overlapping collinear edges: both diagonal splits cover what the quad means.
  push_triangle(u[0], u[1], u[2]);
  push_triangle(u[0], u[2], u[3]);
  push_triangle(u[0], u[1], u[3]);
  push_triangle(u[1], u[2], u[3]);
}

/// Valid pieces of one lanelet polygon: itself when simple, else the quads between facing vertices.
void lanelet_pieces(const Polygon2& p, std::vector<Polygon>& out) {
  for (const Vec2& v : p) {
    if (!v.allFinite()) return;  // a broken lanelet adds nothing rather than poisoning the union
  }
  const auto pts = clean(p);
  if (pts.size() < 3) return;
  Polygon poly(pts.begin(), pts.end());
  if (poly.is_simple()) {
    if (poly.area() == 0) return;
    if (poly.orientation() == CGAL::CLOCKWISE) poly.reverse_orientation();
    out.push_back(std::move(poly));
    return;
  }
  const std::size_t n = p.size();
  if (n % 2 == 0) {
    // [b0 .. b(h-1), c(h-1) .. c0]: vertex i faces vertex n-1-i (lanelet_polygon's layout).
    const std::size_t h = n / 2;
    for (std::size_t i = 0; i + 1 < h; ++i) {
      add_piece({to_point(p[i]), to_point(p[i + 1]), to_point(p[n - 2 - i]), to_point(p[n - 1 - i])}, out);
    }
    return;
  }
  // Odd vertex count: no bound pairing is known; a fan is the documented approximation.
  for (std::size_t i = 1; i + 1 < pts.size(); ++i) add_piece({pts[0], pts[i], pts[i + 1]}, out);
}

struct Segment {
  Vec2 a;
  Vec2 b;
};

/// Does the segment touch the axis-aligned box (Liang-Barsky clip)?
bool segment_hits_box(const Segment& s, double x0, double y0, double x1, double y1) {
  double t0 = 0.0;
  double t1 = 1.0;
  const Vec2 d = s.b - s.a;
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {s.a.x() - x0, x1 - s.a.x(), s.a.y() - y0, y1 - s.a.y()};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
    } else {
      const double t = q[i] / p[i];
      if (p[i] < 0.0) {
        t0 = std::max(t0, t);
      } else {
        t1 = std::min(t1, t);
      }
      if (t0 > t1) return false;
    }
  }
  return true;
}

bool on_segment(const Vec2& p, const Segment& s) {
  if (p.x() < std::min(s.a.x(), s.b.x()) || p.x() > std::max(s.a.x(), s.b.x()) ||
      p.y() < std::min(s.a.y(), s.b.y()) || p.y() > std::max(s.a.y(), s.b.y())) {
    return false;
  }
  return orient(s.a, s.b, p) == 0;
}

/// Does segment r->p cross boundary segment s? Points on the line r->p count as on its right
/// (a consistent symbolic perturbation), so a ray through a vertex is counted once.
bool crosses(const Vec2& r, const Vec2& p, const Segment& s) {
  const bool sa = orient(r, p, s.a) > 0;
  const bool sb = orient(r, p, s.b) > 0;
  if (sa == sb) return false;
  return orient(s.a, s.b, r) * orient(s.a, s.b, p) < 0;
}

bool proper_cross(const Vec2& a, const Vec2& b, const Segment& s) {
  return orient(a, b, s.a) * orient(a, b, s.b) < 0 && orient(s.a, s.b, a) * orient(s.a, s.b, b) < 0;
}

}  // namespace

Polygon2 lanelet_polygon(const std::vector<Vec2>& left_bound, const std::vector<Vec2>& right_bound) {
  if (left_bound.size() < 2 || right_bound.size() < 2) {
    throw std::invalid_argument("lanelet_polygon: each bound needs at least 2 points (left has " +
                                std::to_string(left_bound.size()) + ", right has " +
                                std::to_string(right_bound.size()) + ")");
  }
  for (const auto* b : {&left_bound, &right_bound}) {
    for (const Vec2& v : *b) {
      if (!v.allFinite()) throw std::invalid_argument("lanelet_polygon: a bound point is not finite");
    }
  }
  // Equal counts: split the longest segments of the shorter bound (keeps every original vertex).
  auto densify = [](std::vector<Vec2> b, std::size_t n) {
    while (b.size() < n) {
      std::size_t best = 0;
      double best_len = -1.0;
      for (std::size_t i = 0; i + 1 < b.size(); ++i) {
        const double len = (b[i + 1] - b[i]).squaredNorm();
        if (len > best_len) {
          best_len = len;
          best = i;
        }
      }
      b.insert(b.begin() + static_cast<std::ptrdiff_t>(best) + 1, 0.5 * (b[best] + b[best + 1]));
    }
    return b;
  };
  const std::size_t n = std::max(left_bound.size(), right_bound.size());
  const std::vector<Vec2> l = densify(left_bound, n);
  const std::vector<Vec2> r = densify(right_bound, n);
  Polygon2 poly;
  poly.reserve(2 * n);
  poly.insert(poly.end(), l.begin(), l.end());
  poly.insert(poly.end(), r.rbegin(), r.rend());
  if (signed_area(poly) < 0.0) std::reverse(poly.begin(), poly.end());
  return poly;
}

bool polygons_intersect(const Polygon2& a, const Polygon2& b) {
  const std::size_t na = a.size();
  const std::size_t nb = b.size();
  if (na == 0 || nb == 0) return false;
  // Boundaries meet (touching included), or one polygon lies inside the other.
  for (std::size_t i = 0; i < na; ++i) {
    const Ki::Segment_2 ea(PointI(a[i].x(), a[i].y()), PointI(a[(i + 1) % na].x(), a[(i + 1) % na].y()));
    for (std::size_t j = 0; j < nb; ++j) {
      const Ki::Segment_2 eb(PointI(b[j].x(), b[j].y()), PointI(b[(j + 1) % nb].x(), b[(j + 1) % nb].y()));
      if (CGAL::do_intersect(ea, eb)) return true;
    }
  }
  auto inside = [](const Vec2& p, const Polygon2& poly) {
    std::vector<PointI> pts;
    pts.reserve(poly.size());
    for (const Vec2& v : poly) pts.emplace_back(v.x(), v.y());
    return CGAL::bounded_side_2(pts.begin(), pts.end(), PointI(p.x(), p.y()), Ki()) != CGAL::ON_UNBOUNDED_SIDE;
  };
  return (na >= 3 && inside(b[0], a)) || (nb >= 3 && inside(a[0], b));
}

double intersection_area(const Polygon2& a, const Polygon2& b) {
  const Polygon pa = simple_polygon(a, "intersection_area");
  const Polygon pb = simple_polygon(b, "intersection_area");
  std::vector<Pwh> parts;
  CGAL::intersection(pa, pb, std::back_inserter(parts));
  K::FT area = 0;
  for (const Pwh& p : parts) {
    area += p.outer_boundary().area();
    for (auto h = p.holes_begin(); h != p.holes_end(); ++h) area += h->area();  // holes are clockwise
  }
  return CGAL::to_double(area);
}

struct DrivableArea::Impl {
  PolygonSet set;
  double area = 0.0;
  std::vector<PolygonWithHoles2> regions;
  // Boundary segments of the union in a uniform grid (CSR: cell_start / cell_items).
  std::vector<Segment> segments;
  double x0 = 0.0;
  double y0 = 0.0;
  double cell = 1.0;
  int nx = 0;
  int ny = 0;
  std::vector<std::uint32_t> cell_start;
  std::vector<std::uint32_t> cell_items;
  // One reference point per cell, off the boundary, with its inside status.
  std::vector<Vec2> ref;
  std::vector<std::uint8_t> ref_inside;

  [[nodiscard]] bool cell_index(const Vec2& p, int& ix, int& iy) const {
    const double fx = (p.x() - x0) / cell;
    const double fy = (p.y() - y0) / cell;
    if (!(fx >= 0.0 && fy >= 0.0 && fx < nx && fy < ny)) return false;
    ix = static_cast<int>(fx);
    iy = static_cast<int>(fy);
    return true;
  }
  [[nodiscard]] std::size_t idx(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(ix);
  }

  /// Inside-or-on test of a point in cell c: parity of crossings from the cell's reference point.
  [[nodiscard]] bool point_inside(const Vec2& p, std::size_t c) const {
    bool inside = ref_inside[c] != 0;
    const Vec2& r = ref[c];
    for (std::uint32_t k = cell_start[c]; k < cell_start[c + 1]; ++k) {
      const Segment& s = segments[cell_items[k]];
      if (on_segment(p, s)) return true;
      if (crosses(r, p, s)) inside = !inside;
    }
    return inside;
  }

  void build_grid();
};

void DrivableArea::Impl::build_grid() {
  double xmin = 1e300;
  double ymin = 1e300;
  double xmax = -1e300;
  double ymax = -1e300;
  for (const Segment& s : segments) {
    for (const Vec2& v : {s.a, s.b}) {
      xmin = std::min(xmin, v.x());
      ymin = std::min(ymin, v.y());
      xmax = std::max(xmax, v.x());
      ymax = std::max(ymax, v.y());
    }
  }
  const double w = std::max(xmax - xmin, 1e-3);
  const double h = std::max(ymax - ymin, 1e-3);
  // About 8 cells per boundary segment: a handful of segments per non-empty cell.
  const double target = std::clamp(8.0 * static_cast<double>(segments.size()), 256.0, 1.0e6);
  cell = std::max(std::sqrt(w * h / target), 1e-3);
  cell = std::max({cell, w / 4000.0, h / 4000.0});
  // One empty cell of margin on every side, so the first cell of each row is outside.
  x0 = xmin - cell;
  y0 = ymin - cell;
  nx = static_cast<int>(std::ceil(w / cell)) + 3;
  ny = static_cast<int>(std::ceil(h / cell)) + 3;
  const std::size_t ncell = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);

  const double pad = 1e-9 * std::max({1.0, std::abs(xmin), std::abs(xmax), std::abs(ymin), std::abs(ymax)});
  std::vector<std::uint32_t> count(ncell + 1, 0);
  auto for_cells = [&](const Segment& s, auto&& fn) {
    const int ix0 = static_cast<int>((std::min(s.a.x(), s.b.x()) - pad - x0) / cell);
    const int ix1 = static_cast<int>((std::max(s.a.x(), s.b.x()) + pad - x0) / cell);
    const int iy0 = static_cast<int>((std::min(s.a.y(), s.b.y()) - pad - y0) / cell);
    const int iy1 = static_cast<int>((std::max(s.a.y(), s.b.y()) + pad - y0) / cell);
    for (int iy = std::max(0, iy0); iy <= std::min(ny - 1, iy1); ++iy) {
      for (int ix = std::max(0, ix0); ix <= std::min(nx - 1, ix1); ++ix) {
        const double cx = x0 + ix * cell;
        const double cy = y0 + iy * cell;
        if (segment_hits_box(s, cx - pad, cy - pad, cx + cell + pad, cy + cell + pad)) fn(idx(ix, iy));
      }
    }
  };
  for (const Segment& s : segments) for_cells(s, [&](std::size_t c) { ++count[c + 1]; });
  cell_start.assign(ncell + 1, 0);
  for (std::size_t c = 0; c < ncell; ++c) cell_start[c + 1] = cell_start[c] + count[c + 1];
  cell_items.assign(cell_start[ncell], 0);
  std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
  for (std::uint32_t k = 0; k < segments.size(); ++k) for_cells(segments[k], [&](std::size_t c) { cell_items[fill[c]++] = k; });

  // Reference points: the cell centre unless it lies on a boundary segment of the cell.
  ref.resize(ncell);
  ref_inside.assign(ncell, 0);
  for (int iy = 0; iy < ny; ++iy) {
    for (int ix = 0; ix < nx; ++ix) {
      const std::size_t c = idx(ix, iy);
      Vec2 r(x0 + (ix + 0.5) * cell, y0 + (iy + 0.5) * cell);
      for (int attempt = 1; attempt < 64; ++attempt) {
        bool on = false;
        for (std::uint32_t k = cell_start[c]; k < cell_start[c + 1] && !on; ++k) on = on_segment(r, segments[cell_items[k]]);
        if (!on) break;
        // Irrational-looking offsets, inside the cell.
        r = Vec2(x0 + (ix + 0.5 + 0.37 * std::fmod(0.618034 * attempt, 1.0) - 0.185) * cell,
                 y0 + (iy + 0.5 + 0.37 * std::fmod(0.414214 * attempt, 1.0) - 0.185) * cell);
      }
      ref[c] = r;
    }
    // Sweep the row from the empty margin cell: status flips at every crossing between references.
    bool inside = false;
    for (int ix = 1; ix < nx; ++ix) {
      const std::size_t a = idx(ix - 1, iy);
      const std::size_t b = idx(ix, iy);
      // The segment between two references lies in cells a and b; a segment listed in both counts once.
      for (std::uint32_t k = cell_start[a]; k < cell_start[a + 1]; ++k) {
        if (crosses(ref[a], ref[b], segments[cell_items[k]])) inside = !inside;
      }
      for (std::uint32_t k = cell_start[b]; k < cell_start[b + 1]; ++k) {
        const std::uint32_t item = cell_items[k];
        if (std::find(cell_items.begin() + cell_start[a], cell_items.begin() + cell_start[a + 1], item) !=
            cell_items.begin() + cell_start[a + 1]) {
          continue;
        }
        if (crosses(ref[a], ref[b], segments[item])) inside = !inside;
      }
      ref_inside[b] = inside ? 1 : 0;
    }
  }
}

DrivableArea::DrivableArea() : impl_(std::make_unique<Impl>()) {}

DrivableArea::DrivableArea(const std::vector<Polygon2>& lanelet_polygons) : impl_(std::make_unique<Impl>()) {
  std::vector<Polygon> pieces;
  pieces.reserve(lanelet_polygons.size());
  for (const Polygon2& p : lanelet_polygons) lanelet_pieces(p, pieces);
  if (pieces.empty()) return;
  impl_->set.join(pieces.begin(), pieces.end());

  std::vector<Pwh> pwhs;
  impl_->set.polygons_with_holes(std::back_inserter(pwhs));
  K::FT area = 0;
  auto add_ring = [this](const Polygon& ring, Polygon2& out) {
    out.reserve(ring.size());
    for (auto v = ring.vertices_begin(); v != ring.vertices_end(); ++v) out.push_back(to_vec(*v));
    for (std::size_t i = 0; i < out.size(); ++i) {
      const Segment s{out[i], out[(i + 1) % out.size()]};
      if (s.a != s.b) impl_->segments.push_back(s);
    }
  };
  for (const Pwh& p : pwhs) {
    PolygonWithHoles2 r;
    area += p.outer_boundary().area();
    add_ring(p.outer_boundary(), r.outer);
    for (auto h = p.holes_begin(); h != p.holes_end(); ++h) {
      area += h->area();
      r.holes.emplace_back();
      add_ring(*h, r.holes.back());
    }
    impl_->regions.push_back(std::move(r));
  }
  impl_->area = CGAL::to_double(area);
  impl_->build_grid();
}

DrivableArea::~DrivableArea() = default;
DrivableArea::DrivableArea(DrivableArea&&) noexcept = default;
DrivableArea& DrivableArea::operator=(DrivableArea&&) noexcept = default;

bool DrivableArea::empty() const { return !impl_ || impl_->segments.empty(); }
double DrivableArea::area() const { return impl_ ? impl_->area : 0.0; }
std::vector<PolygonWithHoles2> DrivableArea::regions() const {
  return impl_ ? impl_->regions : std::vector<PolygonWithHoles2>{};
}

bool DrivableArea::contains(const Vec2& p) const {
  if (empty()) return false;
  int ix = 0;
  int iy = 0;
  if (!impl_->cell_index(p, ix, iy)) return false;
  return impl_->point_inside(p, impl_->idx(ix, iy));
}

bool DrivableArea::contains(const OrientedBox& fp) const {
  if (empty()) return false;
  const Impl& m = *impl_;
  const auto c = fp.corners();
  int ix0 = m.nx;
  int iy0 = m.ny;
  int ix1 = -1;
  int iy1 = -1;
  for (const Vec2& p : c) {
    int ix = 0;
    int iy = 0;
    if (!m.cell_index(p, ix, iy)) return false;
    if (!m.point_inside(p, m.idx(ix, iy))) return false;
    ix0 = std::min(ix0, ix);
    iy0 = std::min(iy0, iy);
    ix1 = std::max(ix1, ix);
    iy1 = std::max(iy1, iy);
  }
  // With every corner inside, the footprint leaves the area only if an edge crosses the boundary
  // or a piece of boundary (a hole, a notch) lies strictly inside it.
  const Vec2 hd = fp.heading();
  const double hl = 0.5 * fp.length;
  const double hw = 0.5 * fp.width;
  auto strictly_inside = [&](const Vec2& v) {
    const Vec2 r = v - fp.center;
    const double u = r.dot(hd);
    const double w = -r.x() * hd.y() + r.y() * hd.x();
    if (std::abs(u) > hl + 1e-9 || std::abs(w) > hw + 1e-9) return false;  // cheap reject
    for (int e = 0; e < 4; ++e) {
      if (orient(c[e], c[(e + 1) % 4], v) <= 0) return false;
    }
    return true;
  };
  for (int iy = iy0; iy <= iy1; ++iy) {
    for (int ix = ix0; ix <= ix1; ++ix) {
      const std::size_t cell = m.idx(ix, iy);
      for (std::uint32_t k = m.cell_start[cell]; k < m.cell_start[cell + 1]; ++k) {
        const Segment& s = m.segments[m.cell_items[k]];
        for (int e = 0; e < 4; ++e) {
          if (proper_cross(c[e], c[(e + 1) % 4], s)) return false;
        }
        if (strictly_inside(s.a) || strictly_inside(s.b)) return false;
      }
    }
  }
  return true;
}

bool DrivableArea::contains_exact(const Polygon2& footprint) const {
  if (empty()) return false;
  PolygonSet rest(simple_polygon(footprint, "DrivableArea::contains_exact"));
  rest.difference(impl_->set);
  return rest.is_empty();
}

}  // namespace uap::core
