#include "chapters/ch6/containment_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "resbed/errors.hpp"

namespace resbed::ch6 {

namespace {

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

double distance_to_segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  const Eigen::Vector2d d = b - a;
  const double len2 = d.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + s * d)).norm();
}

}  // namespace

std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> points) {
  if (points.empty()) throw Error("convex_hull: no points");
  std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  std::vector<Eigen::Vector2d> hull(2 * points.size());
  size_t k = 0;
  for (const auto& p : points) {  // lower chain
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0.0) --k;
    hull[k++] = p;
  }
  for (size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {  // upper chain
    while (k >= lower && cross(hull[k - 2], hull[k - 1], points[i]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);  // the last point repeats the first
  return hull;
}

double distance_to_hull(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& p) {
  if (hull.empty()) throw Error("distance_to_hull: empty hull");
  if (hull.size() == 1) return (p - hull[0]).norm();
  if (hull.size() == 2) return distance_to_segment(hull[0], hull[1], p);
  bool inside = true;
  double d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < hull.size(); ++i) {
    const auto& a = hull[i];
    const auto& b = hull[(i + 1) % hull.size()];
    if (cross(a, b, p) < 0.0) inside = false;  // right of a CCW edge
    d = std::min(d, distance_to_segment(a, b, p));
  }
  return inside ? 0.0 : d;
}

bool in_convex_hull(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& p, double tolerance) {
  if (!(tolerance >= 0.0)) throw Error("in_convex_hull: tolerance must be >= 0");
  return distance_to_hull(hull, p) <= tolerance;
}

double containment_error(const Eigen::VectorXd& y, const Eigen::VectorXd& r) {
  if (y.size() != r.size()) throw Error("containment_error: y and r differ in size");
  return (y - r).norm();
}

}  // namespace resbed::ch6
