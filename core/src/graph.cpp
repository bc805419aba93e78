/// @file graph.cpp
#include "resbed/graph.hpp"

#include <cmath>
#include <string>

#include "resbed/errors.hpp"

namespace resbed::graph {

namespace {

void check_adjacency(const Eigen::MatrixXd& a) {
  if (a.rows() != a.cols())
    throw Error("graph: adjacency must be square, got " + std::to_string(a.rows()) + "x" +
                std::to_string(a.cols()));
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    if (a(i, i) != 0.0) throw Error("graph: adjacency diagonal must be zero");
    for (Eigen::Index j = 0; j < a.cols(); ++j)
      if (!(a(i, j) >= 0.0)) throw Error("graph: adjacency entries must be finite and >= 0");
  }
}

void check_agent(const Eigen::MatrixXd& a, int i) {
  if (i < 1 || i > a.rows())
    throw Error("graph: agent " + std::to_string(i) + " outside 1.." + std::to_string(a.rows()));
}

// Agents reachable from agent index 0 following edges "from -> to", where
// edge(from, to) tells whether the edge exists.
template <class Edge>
int reachable_count(Eigen::Index n, Edge edge) {
  std::vector<bool> seen(n, false);
  std::vector<Eigen::Index> stack{0};
  seen[0] = true;
  int count = 1;
  while (!stack.empty()) {
    const Eigen::Index u = stack.back();
    stack.pop_back();
    for (Eigen::Index v = 0; v < n; ++v)
      if (!seen[v] && edge(u, v)) {
        seen[v] = true;
        ++count;
        stack.push_back(v);
      }
  }
  return count;
}

}  // namespace

Eigen::MatrixXd laplacian(const Eigen::MatrixXd& adjacency) {
  check_adjacency(adjacency);
  Eigen::MatrixXd L = -adjacency;
  L.diagonal() = adjacency.rowwise().sum();
  return L;
}

Eigen::MatrixXd adjacency_from_laplacian(const Eigen::MatrixXd& laplacian, double tol) {
  if (laplacian.rows() != laplacian.cols()) throw Error("graph: Laplacian must be square");
  Eigen::MatrixXd a = -laplacian;
  a.diagonal().setZero();
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = 0; j < a.cols(); ++j)
      if (!(a(i, j) >= 0.0)) throw Error("graph: Laplacian off-diagonal entries must be <= 0");
    if (!(std::abs(laplacian.row(i).sum()) <= tol))
      throw Error("graph: Laplacian row " + std::to_string(i + 1) + " does not sum to zero");
  }
  return a;
}

std::vector<int> in_neighbours(const Eigen::MatrixXd& adjacency, int i) {
  check_agent(adjacency, i);
  std::vector<int> out;
  for (Eigen::Index j = 0; j < adjacency.cols(); ++j)
    if (adjacency(i - 1, j) > 0.0) out.push_back(static_cast<int>(j) + 1);
  return out;
}

std::map<int, double> in_neighbour_weights(const Eigen::MatrixXd& adjacency, int i) {
  std::map<int, double> out;
  for (int j : in_neighbours(adjacency, i)) out[j] = adjacency(i - 1, j - 1);
  return out;
}

std::vector<int> out_neighbours(const Eigen::MatrixXd& adjacency, int i) {
  check_agent(adjacency, i);
  std::vector<int> out;
  for (Eigen::Index j = 0; j < adjacency.rows(); ++j)
    if (adjacency(j, i - 1) > 0.0) out.push_back(static_cast<int>(j) + 1);
  return out;
}

Eigen::MatrixXd ring(int N) {
  if (N < 1) throw Error("graph: ring needs N >= 1, got " + std::to_string(N));
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(N, N);
  if (N == 1) return a;
  for (int i = 0; i < N; ++i) {
    const int next = (i + 1) % N;
    a(i, next) = 1.0;
    a(next, i) = 1.0;
  }
  return a;
}

bool is_strongly_connected(const Eigen::MatrixXd& adjacency) {
  check_adjacency(adjacency);
  const Eigen::Index n = adjacency.rows();
  if (n == 0) return false;
  // Information flows j -> i when a_ij > 0.
  const int forward = reachable_count(n, [&](Eigen::Index u, Eigen::Index v) { return adjacency(v, u) > 0.0; });
  const int backward = reachable_count(n, [&](Eigen::Index u, Eigen::Index v) { return adjacency(u, v) > 0.0; });
  return forward == n && backward == n;
}

}  // namespace resbed::graph
