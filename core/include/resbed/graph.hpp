/// @file graph.hpp
/// Weighted digraph utilities of the agent network. Agents are numbered
/// 1..N; matrix row/column i-1 belongs to agent i. a_ij > 0 means agent i
/// receives from agent j (j is an in-neighbour of i, j in N_i), so row i of
/// the adjacency lists what i hears. The Laplacian is L = D - Adj with
/// D = diag(sum_j a_ij) (in-degree), so L 1 = 0.
#pragma once

#include <Eigen/Dense>
#include <map>
#include <vector>

namespace resbed::graph {

/// L = diag(Adj 1) - Adj.
/// @pre Adj square, zero diagonal, a_ij >= 0 (throws resbed::Error otherwise).
Eigen::MatrixXd laplacian(const Eigen::MatrixXd& adjacency);

/// Adj = -L off the diagonal, 0 on it.
/// @pre L square, off-diagonal entries <= 0, each row sum |sum_j L_ij| <= tol
///      (throws resbed::Error otherwise).
Eigen::MatrixXd adjacency_from_laplacian(const Eigen::MatrixXd& laplacian, double tol = 1e-12);

/// In-neighbours N_i = { j : a_ij > 0 } (agents i receives from), ascending.
/// @pre 1 <= i <= N.
std::vector<int> in_neighbours(const Eigen::MatrixXd& adjacency, int i);

/// In-neighbours of i with their weights: { j -> a_ij : a_ij > 0 }.
std::map<int, double> in_neighbour_weights(const Eigen::MatrixXd& adjacency, int i);

/// Out-neighbours { j : a_ji > 0 } (agents that receive from i), ascending.
/// @pre 1 <= i <= N.
std::vector<int> out_neighbours(const Eigen::MatrixXd& adjacency, int i);

/// Undirected ring of N agents with unit weights: i <-> i+1 (mod N).
/// N = 1: the 1x1 zero matrix; N = 2: a single bidirectional edge.
/// @pre N >= 1.
Eigen::MatrixXd ring(int N);

/// True iff every agent is reachable from every other along directed edges
/// (either edge orientation works, as reachability both ways is required).
/// A single agent is strongly connected; an empty graph is not.
bool is_strongly_connected(const Eigen::MatrixXd& adjacency);

}  // namespace resbed::graph
