// Graph utilities, checked on the ring of section 4.6.
#include <gtest/gtest.h>

#include "resbed/errors.hpp"
#include "resbed/graph.hpp"

namespace resbed {
namespace {

// The Laplacian printed in section 4.6.
Eigen::MatrixXd thesis_laplacian() {
  Eigen::MatrixXd L(4, 4);
  L << 2, -1, 0, -1,  //
      -1, 2, -1, 0,   //
      0, -1, 2, -1,   //
      -1, 0, -1, 2;
  return L;
}

TEST(Graph, RingOfFourIsTheThesisLaplacian) {
  const Eigen::MatrixXd a = graph::ring(4);
  EXPECT_EQ(graph::laplacian(a), thesis_laplacian());
  EXPECT_EQ(graph::adjacency_from_laplacian(thesis_laplacian()), a);
  EXPECT_TRUE(graph::is_strongly_connected(a));
  EXPECT_EQ(graph::in_neighbours(a, 1), (std::vector<int>{2, 4}));
  EXPECT_EQ(graph::in_neighbours(a, 3), (std::vector<int>{2, 4}));
  EXPECT_EQ(graph::out_neighbours(a, 2), (std::vector<int>{1, 3}));
  EXPECT_EQ(graph::in_neighbour_weights(a, 4), (std::map<int, double>{{1, 1.0}, {3, 1.0}}));
  EXPECT_LT((graph::laplacian(a) * Eigen::VectorXd::Ones(4)).norm(), 1e-15);
}

TEST(Graph, SmallRings) {
  EXPECT_EQ(graph::ring(1), Eigen::MatrixXd::Zero(1, 1));
  Eigen::MatrixXd two(2, 2);
  two << 0, 1, 1, 0;
  EXPECT_EQ(graph::ring(2), two);
  EXPECT_TRUE(graph::is_strongly_connected(graph::ring(1)));
  EXPECT_THROW(graph::ring(0), Error);
}

TEST(Graph, DirectedEdgesAndConnectivity) {
  // a_ij > 0: i receives from j. Chain 1 -> 2 -> 3 (2 hears 1, 3 hears 2).
  Eigen::MatrixXd chain = Eigen::MatrixXd::Zero(3, 3);
  chain(1, 0) = 1.0;
  chain(2, 1) = 0.5;
  EXPECT_EQ(graph::in_neighbours(chain, 2), (std::vector<int>{1}));
  EXPECT_EQ(graph::out_neighbours(chain, 2), (std::vector<int>{3}));
  EXPECT_TRUE(graph::in_neighbours(chain, 1).empty());
  EXPECT_FALSE(graph::is_strongly_connected(chain));
  Eigen::MatrixXd expectL(3, 3);
  expectL << 0, 0, 0, -1, 1, 0, 0, -0.5, 0.5;
  EXPECT_EQ(graph::laplacian(chain), expectL);
  // Closing the cycle (1 hears 3) makes it strongly connected.
  chain(0, 2) = 2.0;
  EXPECT_TRUE(graph::is_strongly_connected(chain));
  // Two disconnected pairs.
  Eigen::MatrixXd pairs = Eigen::MatrixXd::Zero(4, 4);
  pairs(0, 1) = pairs(1, 0) = pairs(2, 3) = pairs(3, 2) = 1.0;
  EXPECT_FALSE(graph::is_strongly_connected(pairs));
}

TEST(Graph, RejectsInvalidMatrices) {
  Eigen::MatrixXd a = graph::ring(3);
  EXPECT_THROW(graph::in_neighbours(a, 0), Error);
  EXPECT_THROW(graph::out_neighbours(a, 4), Error);
  a(0, 0) = 1.0;
  EXPECT_THROW(graph::laplacian(a), Error);
  a = graph::ring(3);
  a(0, 1) = -1.0;
  EXPECT_THROW(graph::laplacian(a), Error);
  EXPECT_THROW(graph::laplacian(Eigen::MatrixXd::Zero(2, 3)), Error);
  Eigen::MatrixXd L = thesis_laplacian();
  L(0, 0) = 3.0;  // row sum != 0
  EXPECT_THROW(graph::adjacency_from_laplacian(L), Error);
}

}  // namespace
}  // namespace resbed
