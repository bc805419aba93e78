/// @file containment_metrics.hpp
/// The containment objective of thesis chapter 6 in the output plane
/// (q = 2), as pure functions:
///
///   (6.7) Z(t) = { Σ_j ḡ_j y_j(t) : ḡ_j > 0, Σ_j ḡ_j = 1 }  (j over the leaders)
///
/// Z(t) is the relative interior of the convex hull of the leaders' outputs;
/// in_convex_hull() tests the closed hull (boundary included, up to a
/// tolerance), which is what a sampled trace can decide. Degenerate hulls
/// (coincident or collinear leaders, e.g. all leaders at the origin at t = 0
/// from zero initial conditions) are a point or a segment.
///
/// The containment error of follower i is ||y_i − r_i|| with r_i of (6.10)
/// (containment_graph.hpp). Units: those of the outputs (rad for the
/// pendulums).
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace resbed::ch6 {

/// The convex hull of points in the plane, counter-clockwise, without
/// repeated or collinear vertices (Andrew's monotone chain). One vertex for
/// coincident points, two for collinear ones. @pre !points.empty().
std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> points);

/// Euclidean distance from p to the closed hull (0 inside or on it).
/// @pre hull is convex_hull()'s output (non-empty).
double distance_to_hull(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& p);

/// distance_to_hull(hull, p) <= tolerance. @pre tolerance >= 0.
bool in_convex_hull(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& p, double tolerance = 1e-12);

/// ||y − r||. @pre y.size() == r.size().
double containment_error(const Eigen::VectorXd& y, const Eigen::VectorXd& r);

}  // namespace resbed::ch6
