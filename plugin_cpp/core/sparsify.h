// The sparsification front door: one options struct per filter, the graph built once (kNN, or
// the edges of the input's triangles), the dispatch to the weighted-l0 slice (cut_pursuit_l0.h)
// or to the general Cut Pursuit (cut_pursuit.h, Algorithm 3), with alpha searched for a target
// point count on that one graph (alpha_search.h), and the octree (octree.h, Section 4.1).
// The filter declarations (registry_sparsify.cpp) read their defaults from these structs.
#pragma once

#include <Eigen/Core>

#include "common.h"
#include "cut_pursuit.h"
#include "cut_pursuit_l0.h"

namespace mf {

/// The regulariser R of (P) as the filter names it.
enum class SparsifyRegularization {
  L0 = 0,  ///< weighted l0 (33): the l0 slice when the reduced problem is the mean
  L1 = 1,  ///< anisotropic p = q = 1 (F2)
  TV = 2,  ///< isotropic p = 1, q = 2 (F3)
  L2 = 3,  ///< p = q = 2, differentiable (F1): refines towards single points
};

/// The regulariser Q of the reduced problem (R1) as the filter names it.
enum class SparsifyReduced {
  Mean = 0,  ///< the part means (34); beta is ignored
  L2 = 1,    ///< p = q = 2
  L1 = 2,    ///< p = q = 1
  TV = 3,    ///< p = 1, q = 2
};

/// The reduced solver as the filter names it (the order of the filter's choices).
enum class SparsifySolver { PPD = 0, PD = 1 };

/// The graph the energy lives on, as the filter names it.
enum class SparsifyGraph {
  Knn = 0,        ///< the symmetrised k-nearest-neighbour graph (knn_graph, k = l0.k)
  MeshEdges = 1,  ///< the edges of the input's triangles (mesh_edge_graph; k unused)
};

/// Options of generate_cut_pursuit_sparsification. `l0` holds alpha, k, max_iterations,
/// kmeans_iterations, threads, target_points and representative (shared by every variant);
/// the rest selects the variant and the graph. Defaults: the weighted-l0 slice (l0 partition,
/// means) on the kNN graph.
struct SparsifyOptions {
  CutPursuitL0Options l0;
  SparsifyRegularization regularization = SparsifyRegularization::L0;
  SparsifyReduced reduced = SparsifyReduced::Mean;
  double beta = CutPursuitOptions{}.beta;  ///< weight of Q in (R1), >= 0, normalised units
  SparsifySolver solver = SparsifySolver::PPD;
  bool debias = CutPursuitOptions{}.debias;  ///< Section 4.5: return the part means
  SparsifyGraph graph = SparsifyGraph::Knn;
  static constexpr Range kBeta{0, 1e9};  ///< valid range of beta
  /// True for the l0 partition with means: runs cut_pursuit_l0 (the l0 slice).
  bool is_l0_slice() const { return regularization == SparsifyRegularization::L0 && reduced == SparsifyReduced::Mean; }
  /// Throws std::invalid_argument for bad values and for combinations that are not supported.
  void validate() const;
  /// The general Cut Pursuit options these imply (not for the l0 slice).
  CutPursuitOptions cut_pursuit_options() const;
};

/// Builds the graph of P (#P by d) once, the kNN graph (opt.l0.k) or, for SparsifyGraph::MeshEdges,
/// the edges of the triangles F (#F by 3, indices into the rows of P; vertices in no triangle are
/// isolated and stay parts of their own), both with weights 1/|p - q|^2 (graph.h), and runs the
/// variant opt selects: cut_pursuit_l0 for l0 with means (bit for bit the l0 slice),
/// cut_pursuit otherwise; with opt.l0.target_points > 0 alpha is searched on that graph
/// (search_alpha_for_count; result.solves, result.alpha, result.target_reached tell). F is
/// ignored for the kNN graph. The result's representatives are the members nearest to each
/// part's mean; with Representative::NearestInput the points are those members. Throws
/// std::invalid_argument for bad input or options (MeshEdges without faces), Cancelled when
/// progress asks to stop.
CutPursuitResult sparsify(const MatrixXdR& P, const MatrixX3iR& F, const SparsifyOptions& opt,
                          Progress* progress = nullptr);
/// sparsify without faces (the kNN graph; MeshEdges throws).
CutPursuitResult sparsify(const MatrixXdR& P, const SparsifyOptions& opt, Progress* progress = nullptr);

/// Options of generate_octree_sparsification.
struct OctreeSparsifyOptions {
  int levels = 3;   ///< splits of every cell at its mean along every axis, in [1, 20]
  int threads = 0;  ///< OpenMP threads, 0 = all; the result does not depend on it
  static constexpr Range kLevels{1, 20};  ///< valid range of levels
  void validate() const;
};

/// Octree sparsification (Section 4.1) by Cut Pursuit with alpha = beta = 0 (octree_cut_pursuit)
/// on P (#P by d, d <= 64) without a graph (alpha = 0: no edge enters), energies in P's units. Points are the cell means; representatives the
/// members nearest to them.
CutPursuitResult octree_sparsify(const MatrixXdR& P, const OctreeSparsifyOptions& opt, Progress* progress = nullptr);

}  // namespace mf
