#include "chapters/ch6/containment_graph.hpp"

#include <string>

#include "resbed/errors.hpp"

namespace resbed::ch6 {

ContainmentGraph::ContainmentGraph(int followers, int leaders, Eigen::MatrixXd adjacency)
    : n_(followers), m_(leaders), a_(std::move(adjacency)) {
  const int total = n_ + m_;
  if (n_ < 1 || m_ < 1) throw Error("ContainmentGraph: need at least one follower and one leader");
  if (a_.rows() != total || a_.cols() != total)
    throw Error("ContainmentGraph: adjacency must be " + std::to_string(total) + "x" + std::to_string(total));
  for (int i = 0; i < total; ++i)
    for (int j = 0; j < total; ++j) {
      if (!(a_(i, j) >= 0.0)) throw Error("ContainmentGraph: a_ij must be >= 0");
      if (i == j && a_(i, j) != 0.0) throw Error("ContainmentGraph: a_ii must be 0");
      if (i >= n_ && a_(i, j) != 0.0)
        throw Error("ContainmentGraph: leader " + std::to_string(i + 1) + " has an in-neighbour");
    }
  // Assumption 6.2.2: every follower is reached from some leader. Backward
  // reachability from the leaders along in-neighbour edges.
  std::vector<bool> reached(static_cast<size_t>(total), false);
  for (int j = n_; j < total; ++j) reached[static_cast<size_t>(j)] = true;
  for (bool grew = true; grew;) {
    grew = false;
    for (int i = 0; i < n_; ++i) {
      if (reached[static_cast<size_t>(i)]) continue;
      for (int j = 0; j < total; ++j)
        if (a_(i, j) > 0.0 && reached[static_cast<size_t>(j)]) {
          reached[static_cast<size_t>(i)] = grew = true;
          break;
        }
    }
  }
  for (int i = 0; i < n_; ++i)
    if (!reached[static_cast<size_t>(i)])
      throw Error("ContainmentGraph: follower " + std::to_string(i + 1) +
                  " is not reached by any leader (Assumption 6.2.2)");
}

ContainmentGraph ContainmentGraph::from_edges(int followers, int leaders,
                                              const std::vector<std::pair<int, int>>& edges) {
  const int total = followers + leaders;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(total, total);
  for (const auto& [i, j] : edges) {
    if (i < 1 || i > total || j < 1 || j > total)
      throw Error("ContainmentGraph: edge (" + std::to_string(i) + ", " + std::to_string(j) + ") out of range");
    a(i - 1, j - 1) = 1.0;
  }
  return ContainmentGraph(followers, leaders, a);
}

ContainmentGraph ContainmentGraph::thesis_section_6_5() {
  return from_edges(3, 3, {{1, 2}, {2, 1}, {2, 3}, {3, 2}, {1, 4}, {3, 4}, {2, 5}, {3, 6}});
}

Eigen::MatrixXd ContainmentGraph::laplacian() const {
  Eigen::MatrixXd l = -a_;
  for (int i = 0; i < a_.rows(); ++i) l(i, i) = a_.row(i).sum();
  return l;
}

Eigen::MatrixXd ContainmentGraph::l1() const { return laplacian().topLeftCorner(n_, n_); }
Eigen::MatrixXd ContainmentGraph::l2() const { return laplacian().topRightCorner(n_, m_); }

Eigen::MatrixXd ContainmentGraph::containment_weights() const { return -l1().partialPivLu().solve(l2()); }

std::vector<int> ContainmentGraph::in_neighbours(int i) const {
  std::vector<int> out;
  for (int j = 1; j <= n_ + m_; ++j)
    if (weight(i, j) > 0.0) out.push_back(j);
  return out;
}

std::vector<int> ContainmentGraph::out_neighbours(int j) const {
  std::vector<int> out;
  for (int i = 1; i <= n_ + m_; ++i)
    if (weight(i, j) > 0.0) out.push_back(i);
  return out;
}

Eigen::VectorXd containment_reference(const Eigen::MatrixXd& W, const Eigen::VectorXd& Y, int q) {
  if (q < 1 || Y.size() != W.cols() * q)
    throw Error("containment_reference: Y has " + std::to_string(Y.size()) + " entries, expected " +
                std::to_string(W.cols() * q));
  Eigen::VectorXd r = Eigen::VectorXd::Zero(W.rows() * q);
  for (int i = 0; i < W.rows(); ++i)
    for (int j = 0; j < W.cols(); ++j) r.segment(i * q, q) += W(i, j) * Y.segment(j * q, q);
  return r;
}

}  // namespace resbed::ch6
