#include "sparsify.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "alpha_search.h"
#include "octree.h"
#include "memory_guard.h"
#include "part_merge.h"
#include "triangle_mesh.h"
#include "threads.h"

namespace mf {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void check(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

/// Fills res.representatives (the member nearest to each part's mean, smallest index among
/// equals) and, for NearestInput, replaces the points by them.
void set_representatives(const MatrixXdR& P, CutPursuitResult& res, Representative rep) {
  const int C = static_cast<int>(res.sizes.size());
  MatrixXdR mean = MatrixXdR::Zero(C, P.cols());
  for (size_t u = 0; u < res.labels.size(); ++u) mean.row(res.labels[u]) += P.row(static_cast<Eigen::Index>(u));
  for (int c = 0; c < C; ++c) mean.row(c) /= static_cast<double>(res.sizes[c]);
  std::vector<double> best(C, std::numeric_limits<double>::infinity());
  res.representatives.assign(C, 0);
  for (size_t u = 0; u < res.labels.size(); ++u) {
    const int c = res.labels[u];
    const double d = (P.row(static_cast<Eigen::Index>(u)) - mean.row(c)).squaredNorm();
    if (d < best[c]) best[c] = d, res.representatives[c] = static_cast<int>(u);
  }
  if (rep == Representative::NearestInput)
    for (int c = 0; c < C; ++c) res.points.row(c) = P.row(res.representatives[c]);
}

}  // namespace

void SparsifyOptions::validate() const {
  l0.validate();
  require_in(kBeta, beta, "beta");
  check(graph == SparsifyGraph::Knn || graph == SparsifyGraph::MeshEdges, "graph must be knn or mesh_edges");
  if (!is_l0_slice()) cut_pursuit_options().validate();
}

CutPursuitOptions SparsifyOptions::cut_pursuit_options() const {
  CutPursuitOptions o;
  switch (regularization) {
    case SparsifyRegularization::L0: o.partition = PartitionRegularizer::L0; break;
    case SparsifyRegularization::L1: o.partition = PartitionRegularizer::L1, o.p = 1, o.q = 1; break;
    case SparsifyRegularization::TV: o.partition = PartitionRegularizer::TV, o.p = 1, o.q = 2; break;
    case SparsifyRegularization::L2: o.partition = PartitionRegularizer::Differentiable, o.p = 2, o.q = 2; break;
  }
  switch (reduced) {
    case SparsifyReduced::Mean: o.reduced = ReducedRegularizer::Mean; break;
    case SparsifyReduced::L2: o.reduced = ReducedRegularizer::L2; break;
    case SparsifyReduced::L1: o.reduced = ReducedRegularizer::L1; break;
    case SparsifyReduced::TV: o.reduced = ReducedRegularizer::TV, o.reduced_p = 1, o.reduced_q = 2; break;
  }
  o.alpha = l0.alpha;
  o.beta = beta;
  o.solver = solver == SparsifySolver::PD ? ReducedSolver::PD : ReducedSolver::PPD;
  o.debias = debias;
  o.max_iterations = l0.max_iterations;
  o.kmeans_iterations = l0.kmeans_iterations;
  o.threads = l0.threads;
  return o;
}

namespace {
CutPursuitResult sparsify_unscaled(const MatrixXdR& P, const MatrixX3iR& F, const SparsifyOptions& opt,
                                   Progress* progress);
CutPursuitResult octree_unscaled(const MatrixXdR& P, const OctreeSparsifyOptions& opt, Progress* progress);

// Inputs at 1e-160 or 1e200 run on an exact power-of-two rescaling (see rescale_exponent).
template <class Run>
CutPursuitResult rescaled(const MatrixXdR& P, Run&& run) {
  return on_rescaled(P, run, [](CutPursuitResult& r, int e) {
    r.points = times_pow2(r.points, e);
    r.scale = std::ldexp(r.scale, e);
  });
}
}  // namespace

CutPursuitResult sparsify(const MatrixXdR& P, const MatrixX3iR& F, const SparsifyOptions& opt, Progress* progress) {
  opt.validate();
  const ThreadScope threads(opt.l0.threads);  // the graph build and the orderings too
  CutPursuitResult r = rescaled(P, [&](const MatrixXdR& Q) { return sparsify_unscaled(Q, F, opt, progress); });
  if (progress) progress->report(100, "done", true);
  return r;
}

CutPursuitResult sparsify(const MatrixXdR& P, const SparsifyOptions& opt, Progress* progress) {
  return sparsify(P, MatrixX3iR(), opt, progress);
}

namespace {
CutPursuitResult sparsify_unscaled(const MatrixXdR& P, const MatrixX3iR& F, const SparsifyOptions& opt,
                                   Progress* progress) {
  auto t0 = Clock::now();
  // The bar's slices: the graph takes about a third of one solve's time (dragon, bunny) and a
  // few per cent of a target search's (about ten solves).
  const double graph_share = opt.l0.target_points > 0 ? 5 : 30;
  Graph g;
  Progress::Span graph_span(progress, 0, graph_share);
  if (opt.graph == SparsifyGraph::MeshEdges) {
    check(F.rows() > 0,
          "graph = mesh_edges needs the faces of a triangle mesh, but the input has none (a point cloud): "
          "give the faces (numpy: faces=F) or use graph = knn");
    g = mesh_edge_graph(P, F, KnnGraphOptions{}.min_distance_ratio, progress);
  } else {
    KnnGraphOptions gopt;
    gopt.k = opt.l0.k;
    g = knn_graph(P, gopt, progress);
  }
  const double tg = since(t0);
  graph_span.end();
  Progress::Span solve_span(progress, graph_share, 100);
  CutPursuitResult res;
  if (opt.is_l0_slice()) {
    res = opt.l0.target_points > 0 ? cut_pursuit_l0_to_count(P, g, opt.l0, progress)
                                   : cut_pursuit_l0(P, g, opt.l0, progress);
  } else {
    CutPursuitOptions o = opt.cut_pursuit_options();
    // The search keeps beta / alpha as given: with Q = R and beta = alpha the rounds descend J
    // itself and the count falls smoothly with alpha; a fixed beta makes the runs stall at
    // alphas far from it and the count jump (bunny, tv/tv: 33,000 -> a few hundred points).
    const double ratio = opt.beta / (opt.l0.alpha > 0 ? opt.l0.alpha : 1.0);
    auto solve = [&](double alpha, Progress* pr) {
      o.alpha = alpha;
      if (opt.l0.target_points > 0) o.beta = ratio * alpha;
      CutPursuitResult r = cut_pursuit(P, g, o, pr);
      r.beta = o.reduced == ReducedRegularizer::Mean ? 0.0 : o.beta;
      return r;
    };
    // When the count jumps across the target as alpha varies: merge the adjacent parts of the
    // nearest result above it with the closest values (Ward's cost on the values, part_merge.h)
    // down to the target; its energy J is appended (higher than the converged one) and the merge
    // counts as one more iteration, so that energy keeps iterations + 1 entries.
    auto adjust = [&](CutPursuitResult& r, long long target, Progress* pr) {
      MatrixXdR f(P.rows(), P.cols());
      for (Eigen::Index u = 0; u < P.rows(); ++u) f.row(u) = r.points.row(r.labels[u]);
      int C = static_cast<int>(r.points.rows());
      merge_parts_l0(f, g, std::vector<double>(g.num_edges(), 0.0), 0.0, r.labels, C, pr, static_cast<int>(target));
      MatrixXdR pts = MatrixXdR::Zero(C, P.cols());
      std::vector<int> sizes(C, 0);
      for (Eigen::Index u = 0; u < P.rows(); ++u) pts.row(r.labels[u]) += f.row(u), ++sizes[r.labels[u]];
      for (int c = 0; c < C; ++c) pts.row(c) /= sizes[c];
      r.points = std::move(pts);
      r.sizes = std::move(sizes);
      for (Eigen::Index u = 0; u < P.rows(); ++u) f.row(u) = r.points.row(r.labels[u]);
      o.alpha = r.alpha;
      o.beta = ratio * r.alpha;
      r.energy.push_back(cut_pursuit_energy(P, f, g, o, r.scale));
      ++r.iterations;
    };
    if (opt.l0.target_points > 0) {
      AlphaSearchOptions so = alpha_search_options(opt.l0, g);
      so.secant = true;   // the count jumps with alpha: fewer solves than bisection
      so.max_solves = 30;  // each solve is a full Cut Pursuit run: the nearest is returned, said in message
      // A bracket narrower than 0.1 % in alpha whose counts still straddle the 1 % window is a
      // jump (count ~ alpha^-s moves by s * 0.1 % there): stop, and adjust the result above.
      so.alpha_precision = 1e-3;
      res = search_alpha_for_count(P.rows(), so, solve, progress, adjust);
    } else {
      res = solve(opt.l0.alpha, progress);
      res.alpha = opt.l0.alpha;
      res.solves = 1;
    }
    set_representatives(P, res, opt.l0.representative);
  }
  res.seconds_graph = tg;
  return res;
}

}  // namespace

void OctreeSparsifyOptions::validate() const {
  require_in(kLevels, levels, "octree: levels");
  check(threads >= 0 && threads <= 1024, "threads must be in [0, 1024] (0 = all cores)");
}

CutPursuitResult octree_sparsify(const MatrixXdR& P, const OctreeSparsifyOptions& opt, Progress* progress) {
  opt.validate();
  require_memory(octree_memory_estimate(P.rows(), static_cast<int>(P.cols())),
                 "octree of " + std::to_string(P.rows()) + " points",
                 "sparsify a subsample first (pymeshlab: generate_simplified_point_cloud)");
  const ThreadScope threads(opt.threads);
  CutPursuitResult r = rescaled(P, [&](const MatrixXdR& Q) { return octree_unscaled(Q, opt, progress); });
  if (progress) progress->report(100, "done", true);
  return r;
}

namespace {
CutPursuitResult octree_unscaled(const MatrixXdR& P, const OctreeSparsifyOptions& opt, Progress* progress) {
  // No graph: with alpha = 0 its edges enter nothing, and a kNN graph was 99 % of the time (19.5
  // of 19.6 s on 100,000 points in 20-D). Energies in the input's units (times 2^e when rescaled).
  CutPursuitResult res = octree_cut_pursuit(P, opt.levels, opt.threads, progress);
  set_representatives(P, res, Representative::Mean);
  res.alpha = 0;
  res.solves = 1;
  res.seconds_graph = 0;
  return res;
}

}  // namespace

}  // namespace mf
