// Greedy merging of adjacent parts of a piecewise-constant l0 solution while it lowers J0.
#pragma once

#include <vector>

#include "common.h"
#include "graph.h"

namespace mf {

/// Merges adjacent parts of the labelling `label` (#P, values in [0, count)) of the points X
/// (#P by d) on graph g, best first, as long as a merge lowers
///   J0 = 1/2 sum ||x_u - mean of its part||^2 + alpha * sum_{edges between parts} w[e]
/// (w: one weight per graph edge, in the units of X). Merging parts a and b changes J0 by
/// 1/2 |a||b|/(|a|+|b|) ||mean_a - mean_b||^2 - alpha * w(a, b). Deterministic: ties go to the
/// smaller part ids. Relabels in place (parts numbered by first appearance in `label`'s old ids
/// order) and returns the decrease of J0 (>= 0). Throws Cancelled on a stop request.
/// target_count > 0 instead merges best first whatever the sign of the change, until `count` is
/// target_count (or no two parts are adjacent); the return value may then be negative.
double merge_parts_l0(const MatrixXdR& X, const Graph& g, const std::vector<double>& w, double alpha,
                      std::vector<int>& label, int& count, Progress* progress = nullptr, int target_count = 0);

}  // namespace mf
