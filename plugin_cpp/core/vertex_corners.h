// The faces around each vertex, as corner lists (a counting sort of the faces' corners).
#pragma once

#include <vector>

#include "graph.h"  // MatrixX3iR

namespace mf {

// The corners (3 f + k) of each vertex v, in increasing face order: corner[start[v] ..
// start[v + 1]). Sums gathered per vertex over them add in the order a sequential scatter over
// the faces does, so a parallel gather gives the same bits.
struct VertexCorners {
  std::vector<int> start, corner;
  VertexCorners(const MatrixX3iR& F, Eigen::Index nv) : start(static_cast<size_t>(nv) + 1, 0), corner(3 * static_cast<size_t>(F.rows())) {
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k) ++start[F(f, k) + 1];
    for (Eigen::Index v = 0; v < nv; ++v) start[v + 1] += start[v];
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k) corner[fill[F(f, k)]++] = static_cast<int>(3 * f + k);
  }
};

}  // namespace mf
