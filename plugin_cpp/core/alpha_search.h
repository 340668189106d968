// The inverse of Cut Pursuit's alpha -> output size: the alpha that gives a requested number of
// points. Tenbrinck et al. (2019) set alpha by hand; a user asking for N points needs the inverse.
// The number of parts falls (not necessarily strictly) as alpha grows: a larger alpha prices every
// jump higher, so fewer splits pay off. So alpha is bracketed by factors of 8 from the first
// guess, then bisected in log alpha (l0) or narrowed by regula falsi on log count vs log alpha
// (safeguarded by bisection; the l1 / TV / l2 variants, AlphaSearchOptions::secant), until
// |count - N| <= floor(tolerance * N). The graph is built once by the caller; every solve is a
// full, deterministic Cut Pursuit run on it. A missed target is said in result.message with the
// two neighbouring counts.
#pragma once

#include <functional>

#include "common.h"
#include "cut_pursuit_l0.h"
#include "graph.h"

namespace mf {

/// One Cut Pursuit run at the given alpha (on a graph built once). It reports to `progress`,
/// which is null when the search has no progress callback.
using SolveAtAlpha = std::function<CutPursuitResult(double alpha, Progress* progress)>;

/// Brings a result with more points than the target down to `target` points on its own
/// partition (merging adjacent parts), for when no alpha gives the target count: the count
/// jumps across it as alpha varies.
using AdjustToCount = std::function<void(CutPursuitResult& r, long long target, Progress* progress)>;

struct AlphaSearchOptions {
  long long target = 0;     ///< output points wanted, in [1, #P]
  double tolerance = 0.01;  ///< relative: reached when |count - target| <= floor(tolerance * target)
  double alpha0 = 1;        ///< first guess; 0 (or less) starts at 1
  /// The fewest points any alpha gives: the connected components of the graph (parts never
  /// span two; isolated points, e.g. mesh vertices in no triangle, are components of their own).
  long long min_count = 1;
  int max_solves = 60;      ///< solves at most (the best one found is returned, and message says so)
  /// The bisection stops when hi / lo <= 1 + alpha_precision: below that the count changes by
  /// jumps that a finer alpha does not resolve.
  double alpha_precision = 1e-6;
  /// Regula falsi on log count vs log alpha inside the bracket, and the bracket's ends moved
  /// along while bracketing; false: plain bisection from the first guess (the l0 slice's
  /// recorded search, kept bit for bit).
  bool secant = false;
};

/// The search for opt.target_points on graph g: target, tolerance, first guess alpha and the
/// graph's component count as min_count.
AlphaSearchOptions alpha_search_options(const CutPursuitL0Options& opt, const Graph& g);

/// Searches alpha for opt.target output points among num_points inputs. Returns the result
/// nearest to the target (the first of equals), with alpha = the alpha that produced it,
/// solves = the Cut Pursuit runs made and target_reached. Throws std::invalid_argument when the
/// target is outside [1, num_points], below opt.min_count (beyond the tolerance) or above the
/// most points the solver gives at alpha -> 0 (the distinct points for l0), Cancelled when
/// progress asks to stop (between and inside solves).
/// If the search ends outside the tolerance and `adjust` is given, the result with the fewest
/// points above the target is adjusted to it (target_reached then says whether that worked, and
/// `adjusted_from` is its count before the adjustment).
CutPursuitResult search_alpha_for_count(long long num_points, const AlphaSearchOptions& opt,
                                        const SolveAtAlpha& solve, Progress* progress = nullptr,
                                        const AdjustToCount& adjust = {});

}  // namespace mf
