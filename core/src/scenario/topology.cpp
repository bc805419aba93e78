/// @file topology.cpp
/// `topology:`: the communication graph as an adjacency, a Laplacian or a ring.
#include "loader_parts.hpp"

#include "resbed/spec/reader.hpp"

namespace resbed::loader {

using namespace spec;

Eigen::MatrixXd parse_topology(const Node& n) {
  MapReader t(n, "topology", {"adjacency", "laplacian", "ring"});
  const int forms = int(t.has("adjacency")) + int(t.has("laplacian")) + int(t.has("ring"));
  if (n.is_null() || forms == 0) fail(n, "topology", "exactly one of adjacency, laplacian, ring is required");
  if (forms > 1) fail(n, "topology", "give exactly one of adjacency, laplacian, ring (got " + std::to_string(forms) + ")");

  if (const Node* r = t.opt("ring")) {
    const long long N = integer(*r, t.path("ring"));
    if (N < 2 || N > 10000) fail(*r, t.path("ring"), "ring size must be in 2..10000, got " + std::to_string(N));
    Eigen::MatrixXd adj = Eigen::MatrixXd::Zero(N, N);
    for (long long i = 0; i < N; ++i) {
      adj(i, (i + 1) % N) = 1.0;
      adj(i, (i + N - 1) % N) = 1.0;
    }
    return adj;
  }
  const bool lap = t.has("laplacian");
  const std::string key = lap ? "laplacian" : "adjacency";
  const Node& mn = t.req(key);
  const std::string path = t.path(key);
  const Eigen::MatrixXd M = matrix(mn, path);
  if (M.rows() == 0) fail(mn, path, "the graph needs at least one agent");
  if (M.rows() != M.cols()) fail(mn, path, "expected a square N x N matrix, got " + shape(M.rows(), M.cols()));
  const MatrixNode at{mn, path, mn.is_seq()};
  const Eigen::Index N = M.rows();
  Eigen::MatrixXd adj = Eigen::MatrixXd::Zero(N, N);
  for (Eigen::Index i = 0; i < N; ++i) {
    for (Eigen::Index j = 0; j < N; ++j) {
      const std::string ij = std::to_string(i + 1) + std::to_string(j + 1);
      if (lap) {
        if (i != j && M(i, j) > 0.0) {
          fail(at.at(i, j), at.path_at(i, j), "Laplacian off-diagonal entries must be <= 0, got L_" + ij + " = " + fmt(M(i, j)));
        }
        if (i != j) adj(i, j) = -M(i, j);
      } else {
        if (i == j && M(i, j) != 0.0) {
          fail(at.at(i, j), at.path_at(i, j), "adjacency diagonal must be 0 (no self loops), got a_" + ij + " = " + fmt(M(i, j)));
        }
        if (M(i, j) < 0.0) fail(at.at(i, j), at.path_at(i, j), "adjacency entries must be >= 0, got a_" + ij + " = " + fmt(M(i, j)));
        adj(i, j) = M(i, j);
      }
    }
    if (lap) {
      const double sum = M.row(i).sum();
      const double scale = std::max(1.0, M.row(i).cwiseAbs().maxCoeff());
      if (std::abs(sum) > 1e-9 * scale) {
        fail(at.row(i), at.path_row(i), "Laplacian rows must sum to 0, row " + std::to_string(i + 1) + " sums to " + fmt(sum));
      }
    }
  }
  return adj;
}


}  // namespace resbed::loader
