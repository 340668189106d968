// Octree sparsification (Tenbrinck, Gaede, Burger 2019, Section 4.1, Figure 3): every cell split
// at its mean along every axis (2^d children), `levels` times, as Cut Pursuit with alpha = beta = 0.
// The direct recursive splitting it is tested against (the paper's claim: they coincide) is
// plugin_cpp/tests/support/octree_reference.h.
#pragma once

#include <vector>

#include "cut_pursuit.h"
#include "graph.h"

namespace mf {

/// The options that make cut_pursuit an octree of `levels` levels: L1 partition with alpha = 0
/// (the cut is thresholding at the mean along every axis, (F1)/(F2) without edges), the mean as
/// the reduced solution (beta = 0), new parts = the cells themselves (Figure 1d), start from {V}.
CutPursuitOptions octree_options(int levels);

/// cut_pursuit(P, g, octree_options(levels)).
CutPursuitResult octree_cut_pursuit(const MatrixXdR& P, const Graph& g, int levels, Progress* progress = nullptr);

/// The same without a graph (what the filter runs): alpha = 0, so no edge enters; on the
/// edgeless graph of P with unit 1, energies are in P's units.
CutPursuitResult octree_cut_pursuit(const MatrixXdR& P, int levels, int threads, Progress* progress = nullptr);

}  // namespace mf
