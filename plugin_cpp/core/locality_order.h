// Orders points so that neighbours in space are near in memory (Morton / Z-order).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "common.h"
#include "graph.h"

namespace mf {

/// A permutation of the rows of P (#P by d) along the Z-order curve of their first three
/// coordinates (fewer if d < 3), ties broken by index. Graph algorithms run several times faster
/// on data laid out this way, because their random accesses then hit the cache.
std::vector<int> locality_order(const Eigen::Ref<const MatrixXdR>& P);
/// The Z-order (Morton) code of each row of P that locality_order sorts by (21 bits a coordinate).
std::vector<uint64_t> morton_codes(const Eigen::Ref<const MatrixXdR>& P);

/// The graph with vertex order[i] renamed i (edge ids and weights kept).
Graph permute_graph(const Graph& g, const std::vector<int>& order, Progress* progress = nullptr);

/// The working copy both Cut Pursuit solvers run on: the points in locality order, centred and
/// divided by `scale` (the graph's mean edge length: alpha is then scale-invariant, and huge or
/// tiny coordinates keep their precision), and the graph renumbered to match.
struct OrderedCloud {
  std::vector<int> order;   ///< order[i]: the input row of working point i
  Graph graph;              ///< g with vertex order[i] renamed i
  Eigen::RowVectorXd centre;
  MatrixXdR X;              ///< row i = (P.row(order[i]) - centre) / scale
};
OrderedCloud ordered_cloud(const MatrixXdR& P, const Graph& g, double scale, Progress* progress = nullptr);

/// How both Cut Pursuit drivers start: P non-empty and finite, g its graph (else
/// std::invalid_argument), then ordered_cloud in units of g's mean edge length, reported as the
/// "cut pursuit, set-up" stage.
OrderedCloud cut_pursuit_start(const MatrixXdR& P, const Graph& g, Progress* progress);

}  // namespace mf
