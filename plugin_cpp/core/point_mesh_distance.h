// Exact distance from points to a triangle mesh through an axis-aligned bounding-box tree.
#pragma once

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "graph.h"

namespace mf {

/// Closest point on triangle (a, b, c) to p (exact, handles every Voronoi region; a degenerate
/// triangle gives the closest point on its edges).
Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b, const Eigen::Vector3d& c);

/// AABB tree over the triangles F (#F by 3) of V (#V by 3); queries are thread-safe. The
/// triangles are stored in leaf order, so a leaf's triangles are contiguous in memory; the
/// subtrees of the top levels are built as parallel tasks (the layout does not depend on the
/// thread count).
class TriangleTree {
 public:
  TriangleTree(const Eigen::Ref<const MatrixXdR>& V, const MatrixX3iR& F);
  /// Squared distance from p to the nearest triangle.
  double squared_distance(const Eigen::Vector3d& p) const {
    int hint = -1;
    return squared_distance(p, hint);
  }
  /// The same, starting from the distance to the triangle `hint` (a value this function left
  /// there, or -1) and leaving there the nearest triangle found: consecutive queries that are
  /// near each other then prune most of the tree. The value does not depend on the hint (a
  /// minimum of the same exact per-triangle distances).
  double squared_distance(const Eigen::Vector3d& p, int& hint) const;

 private:
  struct Node {
    Eigen::Vector3d lo, hi;
    int left = -1, right = -1;  // children, or -1 for a leaf
    int begin = 0, end = 0;     // leaf: range in tri_
  };
  struct Triangle {
    Eigen::Vector3d a, b, c;
  };
  struct Build;
  // Splits faces order[begin, end) into the subtree rooted at node `id`; the top levels as tasks.
  void build(Build& in, int id, int begin, int end, int depth);
  std::vector<Triangle> tri_;  // in leaf order
  std::vector<Node> nodes_;
};

/// Squared distances (#P) from the rows of P (#P by 3) to the mesh (V, F), in parallel.
/// Queries run in Z-order (each thread a run of nearby points, each query hinted by the last).
Eigen::VectorXd squared_distances_to_mesh(const Eigen::Ref<const MatrixXdR>& P, const Eigen::Ref<const MatrixXdR>& V,
                                          const MatrixX3iR& F);

/// The points whose distances the mesh diff measures: the vertices of (V, F), then its face
/// centroids ((a + b) + c) / 3 (numpy's mean over the corners, bit for bit).
MatrixXdR vertices_and_centroids(const Eigen::Ref<const MatrixXdR>& V, const MatrixX3iR& F);

/// Squared distances from the samples (vertices_and_centroids) of mesh A to the surface of B,
/// and from B's samples to A's surface: the same values as two squared_distances_to_mesh calls,
/// with both trees and both orderings built at once (one per thread) and the queries of both in
/// one parallel loop.
std::pair<Eigen::VectorXd, Eigen::VectorXd> squared_distances_both_ways(const Eigen::Ref<const MatrixXdR>& VA,
                                                                        const MatrixX3iR& FA,
                                                                        const Eigen::Ref<const MatrixXdR>& VB,
                                                                        const MatrixX3iR& FB);

}  // namespace mf
