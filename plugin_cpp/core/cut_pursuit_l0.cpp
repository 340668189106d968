#include "cut_pursuit_l0.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "alpha_search.h"
#include "partition_max_flow.h"
#include "locality_order.h"
#include "part_merge.h"
#include "partition_rounds.h"
#include "two_means.h"
#include "threads.h"

namespace mf {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }


// A part of the partition: the segment [begin, end) of the permutation `perm`.
struct Part {
  long long begin = 0, end = 0;
  bool saturated = false;
  long long size() const { return end - begin; }
};

// What trying to split one part produced.
struct Split {
  bool split = false;
  int count = 0;          // sub-parts
  std::vector<int> sub;   // sub-part of each point of the segment, in [0, count)
  double delta_cut = 0;   // weight of the edges the split cuts
};

// Per-thread scratch space, reused across parts.
struct Workspace {
  PartitionCut::Workspace cut;
  std::vector<int> stack;
  std::vector<double> sums, mu;
  TwoMeansWorkspace km;
};

// Cut Pursuit for J0 on coordinates X (#P by d, already normalised and in locality order).
class Solver {
 public:
  Solver(const MatrixXdR& X, const Graph& g, const CutPursuitL0Options& opt, Progress* progress)
      : X_(X), g_(g), opt_(opt), n_(static_cast<int>(X.rows())), d_(static_cast<int>(X.cols())),
        part_of_(n_), local_(n_), w_(g.nbr.size()), cap_(g.nbr.size()), terminal_(n_, 0.0), cut_(g, progress) {
    // Per CSR slot (sequential access): weights in the units of X (coordinates divided by the
    // mean edge length) and alpha * w as cut capacities.
    const double s2 = g.mean_edge_length * g.mean_edge_length;
    for (size_t s = 0; s < w_.size(); ++s) {
      w_[s] = g.w[g.edge[s]] * s2;
      cap_[s] = opt.alpha * opt.split_alpha_ratio * w_[s];
    }
  }

  // Initial partition: the graph's connected components (Algorithm 1 starts from {V}; a
  // disconnected graph has no edge between its components, so they are parts already).
  void init() {
    int count = 0;
    std::vector<int> comp = connected_components(g_, &count);
    std::vector<long long> start(count + 1, 0);
    for (int u = 0; u < n_; ++u) ++start[comp[u] + 1];
    for (int c = 0; c < count; ++c) start[c + 1] += start[c];
    perm_.resize(n_);
    std::vector<long long> fill(start.begin(), start.end() - 1);
    for (int u = 0; u < n_; ++u) perm_[fill[comp[u]]++] = u;
    parts_.resize(count);
    for (int c = 0; c < count; ++c) {
      parts_[c] = Part{start[c], start[c + 1], start[c + 1] - start[c] < 2};
      relabel(c);
    }
    data_.resize(count);
    for (int c = 0; c < count; ++c) data_[c] = part_data(c);
  }

  // J0 = data term + alpha * weight of the edges between parts.
  double energy() const {
    double data = 0;
    for (double x : data_) data += x;
    return data + opt_.alpha * cut_weight_;  // at the final alpha, also when splitting below it
  }

  // One round: try to split every unsaturated part; returns the number of accepted splits.
  int iterate(int threads, Progress* progress) {
    progress_ = progress;
    std::vector<int> active;
    std::vector<Split> result = split_unsaturated<Workspace>(parts_, threads, progress, active,
                                                             [&](int c, Workspace& ws) { return split(c, ws); });
    // Apply in part order: a split part keeps its id for its first piece, the others are appended.
    std::vector<int> slot(parts_.size(), -1);
    for (size_t j = 0; j < active.size(); ++j) slot[active[j]] = static_cast<int>(j);
    const int before = static_cast<int>(parts_.size());
    int accepted = 0;
    std::vector<long long> count;
    std::vector<int> tmp;
    for (int c = 0; c < before; ++c) {
      if (slot[c] < 0) continue;
      Split& s = result[slot[c]];
      if (!s.split) {
        parts_[c].saturated = true;  // its cut problem only depends on its own points: final
        continue;
      }
      ++accepted;
      cut_weight_ += s.delta_cut;
      group_by_subpart(perm_, parts_[c].begin, s.sub, s.count, count, tmp, [&](int q, long long b, long long e) {
        const int id = q == 0 ? c : static_cast<int>(parts_.size());
        if (q == 0) parts_[c] = Part{b, e, e - b < 2};
        else parts_.push_back(Part{b, e, e - b < 2});
        relabel(id);
      });
    }
    // Data terms of the changed parts (in parallel; each is a serial sum, so deterministic).
    data_.resize(parts_.size());
    std::vector<int> changed;
    for (int c = 0; c < before; ++c)
      if (slot[c] >= 0 && result[slot[c]].split) changed.push_back(c);
    for (int c = before; c < static_cast<int>(parts_.size()); ++c) changed.push_back(c);
#pragma omp parallel for num_threads(threads) schedule(dynamic, 64)
    for (long long j = 0; j < static_cast<long long>(changed.size()); ++j) data_[changed[j]] = part_data(changed[j]);
    return accepted;
  }

  long long saturated_points() const {
    long long s = 0;
    for (const Part& p : parts_)
      if (p.saturated) s += p.size();
    return s;
  }
  bool all_saturated() const {
    return std::all_of(parts_.begin(), parts_.end(), [](const Part& p) { return p.saturated; });
  }
  const std::vector<Part>& parts() const { return parts_; }
  const std::vector<int>& perm() const { return perm_; }

 private:
  void relabel(int c) {
    for (long long i = parts_[c].begin; i < parts_[c].end; ++i) {
      part_of_[perm_[i]] = c;
      local_[perm_[i]] = static_cast<int>(i - parts_[c].begin);
    }
  }

  // 1/2 sum ||x - mean||^2 over the part.
  double part_data(int c) const {
    const Part& p = parts_[c];
    Eigen::VectorXd mu = Eigen::VectorXd::Zero(d_);
    for (long long i = p.begin; i < p.end; ++i) mu += X_.row(perm_[i]).transpose();
    mu /= static_cast<double>(p.size());
    double s = 0;
    for (long long i = p.begin; i < p.end; ++i) s += (X_.row(perm_[i]).transpose() - mu).squaredNorm();
    return 0.5 * s;
  }

  // The isotropic cut of Section 3.2, Case 3, on part c, then the connected components of each
  // side (Figure 1c); accepted only if it lowers J0.
  Split split(int c, Workspace& ws) {
    Split out;
    const Part& p = parts_[c];
    const long long m = p.size();
    if (m < 2) return out;
    const int* v = perm_.data() + p.begin;
    const int d = d_;
    ws.mu.assign(d, 0.0);
    double* mu = ws.mu.data();
    for (long long i = 0; i < m; ++i)
      for (int k = 0; k < d; ++k) mu[k] += X_(v[i], k);
    for (int k = 0; k < d; ++k) mu[k] /= static_cast<double>(m);
    // The direction: 2-means (16).
    if (!two_means_direction(X_, v, m, mu, opt_.kmeans_iterations, ws.km)) return out;
    // Capacities (F3): <grad D(f), gamma> = <mu - x_u, gamma>, so points with
    // <x_u - mu, gamma> > 0 gain from moving along +gamma (source side), the others along
    // -gamma (sink side); each edge inside the part costs alpha * w(u, v), the jump of (33).
    for (long long i = 0; i < m; ++i) {
      double a = 0;
      for (int k = 0; k < d; ++k) a += (X_(v[i], k) - mu[k]) * ws.km.gamma[k];
      terminal_[v[i]] = a;
    }
    cut_.solve(v, m, part_of_.data(), c, terminal_.data(), cap_.data(), ws.cut, progress_);
    bool any_src = false, any_sink = false;
    for (long long i = 0; i < m && !(any_src && any_sink); ++i) (cut_.source_side(v[i]) ? any_src : any_sink) = true;
    if (!(any_src && any_sink)) return out;
    // Connected components of each side.
    out.sub.assign(m, -1);
    int count = 0;
    for (long long i0 = 0; i0 < m; ++i0) {
      if (out.sub[i0] >= 0) continue;
      const bool side = cut_.source_side(v[i0]);
      out.sub[i0] = count;
      ws.stack.assign(1, static_cast<int>(i0));
      while (!ws.stack.empty()) {
        const int u = v[ws.stack.back()];
        ws.stack.pop_back();
        for (long long j = g_.offset[u]; j < g_.offset[u + 1]; ++j) {
          const int nb = g_.nbr[j];
          if (part_of_[nb] != c) continue;
          const int l = local_[nb];
          if (out.sub[l] < 0 && cut_.source_side(nb) == side) {
            out.sub[l] = count;
            ws.stack.push_back(l);
          }
        }
      }
      ++count;
    }
    // Change of J0: the data term drops by 1/2 sum_q |A_q| |mean_q - mu|^2 (parallel axes);
    // the newly cut edges add alpha * w.
    ws.sums.assign(static_cast<size_t>(count) * (d + 1), 0.0);
    for (long long i = 0; i < m; ++i) {
      double* s = ws.sums.data() + static_cast<size_t>(out.sub[i]) * (d + 1);
      for (int k = 0; k < d; ++k) s[k] += X_(v[i], k);
      s[d] += 1;
    }
    double data_gain = 0;
    for (int q = 0; q < count; ++q) {
      const double* s = ws.sums.data() + static_cast<size_t>(q) * (d + 1);
      double dd = 0;
      for (int k = 0; k < d; ++k) dd += (s[k] / s[d] - mu[k]) * (s[k] / s[d] - mu[k]);
      data_gain += s[d] * dd;
    }
    double cut = 0;
    for (long long i = 0; i < m; ++i) {
      const int u = v[i];
      for (long long j = g_.offset[u]; j < g_.offset[u + 1]; ++j) {
        const int nb = g_.nbr[j];
        if (nb > u && part_of_[nb] == c && out.sub[local_[nb]] != out.sub[i]) cut += w_[j];
      }
    }
    out.delta_cut = cut;
    out.count = count;
    out.split = -0.5 * data_gain + opt_.alpha * opt_.split_alpha_ratio * cut < 0;
    if (!out.split) out.sub.clear();
    return out;
  }

  const MatrixXdR& X_;
  const Graph& g_;
  const CutPursuitL0Options& opt_;
  int n_, d_;
  std::vector<int> perm_, part_of_, local_;
  std::vector<Part> parts_;
  std::vector<double> data_;      // data term of each part
  std::vector<double> w_, cap_;   // per CSR slot: normalised weight, alpha * weight
  std::vector<double> terminal_;  // per vertex, written by the part that owns it
  PartitionCut cut_;
  Progress* progress_ = nullptr;  // of the running iterate(), polled inside the cuts
  double cut_weight_ = 0;
};

}  // namespace

void CutPursuitL0Options::validate() const {
  require_in(kAlpha, alpha, "alpha");
  require_in(kK, k, "k (neighbours)");
  require_in(kMaxIterations, max_iterations, "max_iterations");
  require(kmeans_iterations >= 1 && kmeans_iterations <= 1000, "kmeans_iterations must be in [1, 1000]");
  require(threads >= 0 && threads <= 1024, "threads must be in [0, 1024] (0 = all cores)");
  require_in(kTargetPoints, static_cast<double>(target_points), "target_points (0 = no target)");
  require_in(kSplitAlphaRatio, split_alpha_ratio, "split_alpha_ratio");
  require(std::isfinite(target_tolerance) && target_tolerance >= 0 && target_tolerance < 1,
          "target_tolerance must be in [0, 1)");
  require(representative == Representative::Mean || representative == Representative::NearestInput,
          "representative must be mean or nearest_input");
}

CutPursuitResult cut_pursuit_l0(const MatrixXdR& P, const Graph& g, const CutPursuitL0Options& opt,
                                Progress* progress) {
  opt.validate();
  const ThreadScope scope(opt.threads);  // the max-flow set-up and the orderings too
  auto t0 = Clock::now();
  CutPursuitResult res;
  res.scale = g.mean_edge_length;
  const long long n = P.rows();
  const OrderedCloud oc = cut_pursuit_start(P, g, progress);
  const std::vector<int>& order = oc.order;
  const Graph& h = oc.graph;
  const MatrixXdR& X = oc.X;
  const int threads = thread_count(opt.threads);
  Solver s(X, h, opt, progress);
  if (progress) progress->tick();
  s.init();
  if (progress) progress->tick();
  res.energy.push_back(s.energy());
  for (int it = 0; it < opt.max_iterations && !s.all_saturated(); ++it) {
    if (progress)
      progress->report(cut_pursuit_percent(it, s.saturated_points(), n), "cut pursuit, iteration " + std::to_string(it + 1));
    s.iterate(threads, progress);
    res.iterations = it + 1;
    res.energy.push_back(s.energy());
  }
  res.converged = s.all_saturated();
  // Internal labels (Z-order index -> part), then the optional merge of adjacent parts.
  std::vector<int> lab(n);
  int C = static_cast<int>(s.parts().size());
  for (int c = 0; c < C; ++c)
    for (long long i = s.parts()[c].begin; i < s.parts()[c].end; ++i) lab[s.perm()[i]] = c;
  if (opt.merge && C > 1) {
    std::vector<double> wn(h.w);
    for (double& x : wn) x *= res.scale * res.scale;
    const int before = C;
    const double drop = merge_parts_l0(X, h, wn, opt.alpha, lab, C, progress);
    res.energy.back() -= drop;  // the last value is that of the returned partition
    res.merged = before - C;
  }
  // Parts numbered by their smallest input index: the output does not depend on internal order.
  std::vector<std::vector<int>> members(C);
  for (long long i = 0; i < n; ++i) members[lab[i]].push_back(order[i]);
  std::vector<std::pair<int, int>> first(C);
  for (int c = 0; c < C; ++c) first[c] = {*std::min_element(members[c].begin(), members[c].end()), c};
  std::sort(first.begin(), first.end());
  res.points.resize(C, P.cols());
  res.labels.assign(n, 0);
  res.sizes.resize(C);
  res.representatives.resize(C);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int r = 0; r < C; ++r) {
    std::vector<int>& mem = members[first[r].second];
    // Mean of the original coordinates, summed in input order so that it is reproducible.
    std::sort(mem.begin(), mem.end());
    Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(P.cols());
    for (int u : mem) {
      sum += P.row(u);
      res.labels[u] = r;
    }
    res.points.row(r) = sum / static_cast<double>(mem.size());
    res.sizes[r] = static_cast<int>(mem.size());
    // The member nearest to the mean (smallest index among equals).
    int best = mem.front();
    double bd = std::numeric_limits<double>::infinity();
    for (int u : mem) {
      double dd = (P.row(u) - res.points.row(r)).squaredNorm();
      if (dd < bd) bd = dd, best = u;
    }
    res.representatives[r] = best;
  }
  if (opt.representative == Representative::NearestInput)
    for (int r = 0; r < C; ++r) res.points.row(r) = P.row(res.representatives[r]);
  res.alpha = opt.alpha;
  res.seconds_solve = since(t0);
  if (progress) progress->report(100, "cut pursuit done", true);
  return res;
}

CutPursuitResult cut_pursuit_l0_to_count(const MatrixXdR& P, const Graph& g, const CutPursuitL0Options& opt,
                                         Progress* progress) {
  opt.validate();
  const AlphaSearchOptions search = alpha_search_options(opt, g);
  CutPursuitL0Options o = opt;
  o.target_points = 0;
  return search_alpha_for_count(
      P.rows(), search,
      [&](double alpha, Progress* pr) {
        o.alpha = alpha;
        return cut_pursuit_l0(P, g, o, pr);
      },
      progress);
}

double l0_energy(const MatrixXdR& P, const Graph& g, const std::vector<int>& labels, double alpha,
                 double scale) {
  require(static_cast<long long>(labels.size()) == P.rows() && g.n == P.rows(), "size mismatch");
  int C = labels.empty() ? 0 : *std::max_element(labels.begin(), labels.end()) + 1;
  MatrixXdR sum = MatrixXdR::Zero(C, P.cols());
  std::vector<double> cnt(C, 0);
  for (long long u = 0; u < P.rows(); ++u) {
    sum.row(labels[u]) += P.row(u);
    cnt[labels[u]] += 1;
  }
  for (int c = 0; c < C; ++c)
    if (cnt[c] > 0) sum.row(c) /= cnt[c];
  double data = 0;
  for (long long u = 0; u < P.rows(); ++u) data += (P.row(u) - sum.row(labels[u])).squaredNorm();
  double cut = 0;
  for (long long e = 0; e < g.num_edges(); ++e)
    if (labels[g.src[e]] != labels[g.dst[e]]) cut += g.w[e];
  // Normalised units: lengths divided by `scale`, so data / scale^2 and weights * scale^2.
  return 0.5 * data / (scale * scale) + alpha * cut * scale * scale;
}

}  // namespace mf
