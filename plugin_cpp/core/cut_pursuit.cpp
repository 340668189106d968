// Cut Pursuit for the general regularisers (Algorithm 1). One file of about 800 lines: the Solver
// class keeps the partition, the reduced problem's warm starts and the flow graph as private
// state that its driver, cut_pursuit(), alone uses; splitting it would expose that state.
#include "cut_pursuit.h"

#include "two_means.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_map>

#include "ball_projection.h"
#include "partition_max_flow.h"
#include "locality_order.h"
#include "partition_rounds.h"
#include "threads.h"

namespace mf {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Part {
  long long begin = 0, end = 0;
  bool saturated = false;
  /// The last round's cut of this (same) part found no split; Solver::cut_grad_ holds the
  /// gradient it was cut with. The cut is a deterministic function of the gradient (and of the
  /// part's points and edges), so a bit-identical gradient gives the same no-split again.
  bool unsplit = false;
  long long size() const { return end - begin; }
};

struct Split {
  bool split = false;
  int count = 0;
  std::vector<int> sub;  // sub-part of each point of the segment
};

struct Workspace {
  PartitionCut::Workspace cut;
  std::vector<int> stack;
  std::vector<double> grad, term, sums;
  TwoMeansWorkspace km;
  std::vector<std::uint64_t> cell;
};

bool mean_reduced(const CutPursuitOptions& o) { return o.reduced == ReducedRegularizer::Mean || o.beta == 0; }

class Solver {
 public:
  Solver(const MatrixXdR& X, const Graph& g, const CutPursuitOptions& opt, Progress* progress)
      : X_(X), g_(g), opt_(opt), n_(static_cast<int>(X.rows())), d_(static_cast<int>(X.cols())), part_of_(n_),
        local_(n_), w_(g.nbr.size()), coef_(g.nbr.size()), cap_(g.nbr.size()), cut_(g, progress) {
    const double s2 = g.mean_edge_length * g.mean_edge_length;
    const PartitionRegularizer R = opt.partition;
    for (size_t s = 0; s < w_.size(); ++s) {
      if ((s & 0xFFFF) == 0 && progress) progress->tick();
      w_[s] = g.w[g.edge[s]] * s2;
      coef_[s] = R == PartitionRegularizer::L0 ? w_[s] : std::sqrt(w_[s]);
      cap_[s] = opt.alpha * coef_[s];
    }
    // Per undirected edge: the weight of R in the energy and r of Q.
    const long long E = g.num_edges();
    wr_.resize(E);
    wq_.resize(E);
    const ReducedProblemOptions ro = opt.reduced_options();
    for (long long e = 0; e < E; ++e) {
      if ((e & 0xFFFF) == 0 && progress) progress->tick();
      const double w = g.w[e] * s2;
      wr_[e] = R == PartitionRegularizer::L0 ? w : (R == PartitionRegularizer::Differentiable ? std::pow(w, 0.5 * opt.p) : std::sqrt(w));
      wq_[e] = ro.p == 1 ? std::sqrt(w) : (ro.p == 2 ? w : std::pow(w, 0.5 * ro.p));
    }
    rp_ = R == PartitionRegularizer::Differentiable ? opt.p : 1;
    rq_ = R == PartitionRegularizer::L1 ? 1 : opt.q;
    persistent_ = mean_reduced(opt) && (R == PartitionRegularizer::L0 || opt.alpha == 0);
  }

  void init() {
    int count = 1;
    std::vector<int> comp(n_, 0);
    if (opt_.split_components) comp = connected_components(g_, &count);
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
    c_ = MatrixXdR::Zero(count, d_);
    for (int c = 0; c < count; ++c) {
      for (long long i = parts_[c].begin; i < parts_[c].end; ++i) c_.row(c) += X_.row(perm_[i]);
      c_.row(c) /= static_cast<double>(parts_[c].size());
    }
  }

  // Reduced problem on the current partition (warm start from c_ and, after a split, from the
  // duals of the previous partition: each new reduced edge keeps its parents' dual, the edges
  // inside a split part start at 0), then J of (P).
  double reduce(int threads, Progress* progress, ReducedSolveStats* st) {
    ReducedGraph old = std::move(rg_);
    rg_ = build_reduced_graph(X_, g_, part_of_, static_cast<int>(parts_.size()), wq_, &wr_, threads, progress);
    if (progress) progress->tick();
    if (static_cast<long long>(from_.size()) == rg_.m && y_.rows() == old.num_edges() && old.m > 0) {
      MatrixXdR y = MatrixXdR::Zero(rg_.num_edges(), d_);
      for (long long e = 0; e < rg_.num_edges(); ++e) {
        const int a = from_[rg_.src[e]], b = from_[rg_.dst[e]];
        if (a == b) continue;
        for (long long s = old.offset[a]; s < old.offset[a + 1]; ++s) {
          const int f = old.incident[s];
          if (old.src[f] + old.dst[f] - a != b) continue;
          y.row(e) = a < b ? y_.row(f) : Eigen::RowVectorXd(-y_.row(f));
          break;
        }
      }
      y_ = std::move(y);
    } else {
      y_.resize(0, d_);
    }
    from_.clear();
    ReducedProblemOptions ro = opt_.reduced_options();
    ro.threads = threads;
    ro.tolerance = tolerance_;
    *st = solve_reduced(rg_, ro, c_, progress, &y_);
    ++solves_;
    return energy_of(c_);
  }

  // Re-solves the reduced problem on the current partition and reduced graph (warm start).
  double resolve(int threads, Progress* progress, ReducedSolveStats* st) {
    ReducedProblemOptions ro = opt_.reduced_options();
    ro.threads = threads;
    ro.tolerance = tolerance_;
    *st = solve_reduced(rg_, ro, c_, progress, &y_);
    ++solves_;
    return energy_of(c_);
  }
  int solves() const { return solves_; }
  void set_tolerance(double t) { tolerance_ = t; }

  // Merges adjacent parts whose values differ by at most tol (max norm) into one, with the
  // size-weighted mean as its value, and rebuilds the reduced graph. As parallel-cut-pursuit's
  // Cp_d1::compute_merge_chains: reduced edges in order, each end compared through the value of
  // its chain's root (the smallest part id), so a chain does not drift by tol per link.
  // Deterministic. Returns the number of parts removed.
  int merge_equal(double tol, int threads, Progress* progress) {
    const int m = static_cast<int>(parts_.size());
    std::vector<int> up(m);
    for (int a = 0; a < m; ++a) up[a] = a;
    auto find = [&](int x) {
      while (up[x] != x) x = up[x] = up[up[x]];
      return x;
    };
    int merged = 0;
    for (long long e = 0; e < rg_.num_edges(); ++e) {
      int a = find(rg_.src[e]), b = find(rg_.dst[e]);
      if (a == b) continue;
      double dmax = 0;
      for (int j = 0; j < d_; ++j) dmax = std::max(dmax, std::abs(c_(a, j) - c_(b, j)));
      if (dmax > tol) continue;
      if (a > b) std::swap(a, b);
      up[b] = a;
      ++merged;
    }
    if (merged == 0) return 0;
    // New ids: roots in increasing order; members in old id order, so perm_ stays grouped.
    std::vector<int> id(m, -1);
    int count = 0;
    for (int a = 0; a < m; ++a)
      if (find(a) == a) id[a] = count++;
    std::vector<long long> start(count + 1, 0);
    MatrixXdR c2 = MatrixXdR::Zero(count, d_);
    for (int a = 0; a < m; ++a) {
      const int r = id[find(a)];
      start[r + 1] += parts_[a].size();
      c2.row(r) += static_cast<double>(parts_[a].size()) * c_.row(a);
    }
    for (int r = 0; r < count; ++r) {
      c2.row(r) /= static_cast<double>(start[r + 1]);
      start[r + 1] += start[r];
    }
    std::vector<int> perm(n_);
    std::vector<long long> fill(start.begin(), start.end() - 1);
    for (int a = 0; a < m; ++a) {
      const int r = id[find(a)];
      for (long long i = parts_[a].begin; i < parts_[a].end; ++i) perm[fill[r]++] = perm_[i];
    }
    perm_ = std::move(perm);
    parts_.resize(count);
    for (int r = 0; r < count; ++r) {
      parts_[r] = Part{start[r], start[r + 1], start[r + 1] - start[r] < 2};
      relabel(r);
    }
    c_ = std::move(c2);
    ReducedGraph old = std::move(rg_);
    rg_ = build_reduced_graph(X_, g_, part_of_, count, wq_, &wr_, threads, progress);
    // Duals: the k-weighted mean of the merged edges' (keeps K^* y of every part; stays in the
    // dual ball, a convex combination).
    if (y_.rows() == old.num_edges()) {
      const double p = opt_.reduced_options().p;
      auto k = [p](double w) { return p == 1 ? w : std::pow(w, 1.0 / p); };
      MatrixXdR y = MatrixXdR::Zero(rg_.num_edges(), d_);
      std::vector<double> ksum(rg_.num_edges(), 0.0);
      for (long long f = 0; f < old.num_edges(); ++f) {
        const int a = id[find(old.src[f])], b = id[find(old.dst[f])];
        if (a == b) continue;
        const int lo = std::min(a, b), hi = std::max(a, b);
        long long e = rg_.offset[lo];
        while (rg_.src[rg_.incident[e]] + rg_.dst[rg_.incident[e]] - lo != hi) ++e;
        e = rg_.incident[e];
        const double kf = k(old.weight[f]);
        y.row(e) += (a < b ? kf : -kf) * y_.row(f);
        ksum[e] += kf;
      }
      for (long long e = 0; e < rg_.num_edges(); ++e)
        if (ksum[e] > 0) y.row(e) /= ksum[e];
      y_ = std::move(y);
    }
    return merged;
  }

  double energy_of(const MatrixXdR& c) const {
    double e = reduced_energy(rg_, c, 1, 1, 0);  // the data term
    if (opt_.alpha == 0) return e;
    if (opt_.partition == PartitionRegularizer::L0) {
      double cut = 0;
      for (double x : rg_.weight2) cut += x;
      return e + opt_.alpha * cut;
    }
    return e + opt_.alpha * (reduced_energy(rg_, c, rp_, rq_, 1, &rg_.weight2) - reduced_energy(rg_, c, 1, 1, 0));
  }

  MatrixXdR means() const {
    MatrixXdR m(rg_.m, d_);
    for (int a = 0; a < rg_.m; ++a) m.row(a) = rg_.mean(a);
    return m;
  }

  // One partition step; returns the number of parts split.
  int iterate(int threads, Progress* progress) {
    progress_ = progress;
    if (!persistent_)
      for (Part& p : parts_) p.saturated = p.size() < 2;
    std::vector<int> active;
    std::vector<Split> result = split_unsaturated<Workspace>(parts_, threads, progress, active,
                                                             [&](int c, Workspace& ws) { return split(c, ws); });
    std::vector<int> slot(parts_.size(), -1);
    for (size_t j = 0; j < active.size(); ++j) slot[active[j]] = static_cast<int>(j);
    const int before = static_cast<int>(parts_.size());
    int accepted = 0;
    std::vector<long long> count;
    std::vector<int> tmp;
    std::vector<int> parent;  // the part each new part came from
    for (int c = 0; c < before; ++c) {
      if (slot[c] < 0) continue;
      Split& s = result[slot[c]];
      if (!s.split) {
        parts_[c].saturated = true;
        parts_[c].unsplit = true;
        continue;
      }
      ++accepted;
      group_by_subpart(perm_, parts_[c].begin, s.sub, s.count, count, tmp, [&](int q, long long b, long long e) {
        const int id = q == 0 ? c : static_cast<int>(parts_.size());
        if (q == 0) {
          parts_[c] = Part{b, e, e - b < 2};
        } else {
          parts_.push_back(Part{b, e, e - b < 2});
          parent.push_back(c);
        }
        relabel(id);
      });
    }
    // New parts start from their parent's value (the warm start of the reduced solve).
    from_.resize(parts_.size());
    for (int c = 0; c < before; ++c) from_[c] = c;
    for (size_t i = 0; i < parent.size(); ++i) from_[before + i] = parent[i];
    MatrixXdR c2(parts_.size(), d_);
    c2.topRows(before) = c_;
    for (size_t i = 0; i < parent.size(); ++i) c2.row(before + i) = c_.row(parent[i]);
    c_ = std::move(c2);
    return accepted;
  }

  bool all_saturated() const {
    return std::all_of(parts_.begin(), parts_.end(), [](const Part& p) { return p.saturated; });
  }
  long long saturated_points() const {
    long long s = 0;
    for (const Part& p : parts_)
      if (p.saturated) s += p.size();
    return s;
  }

  // State snapshot, to undo a round that raised the energy.
  struct State {
    std::vector<int> perm, part_of, local;
    std::vector<Part> parts;
    MatrixXdR c, y;
    ReducedGraph rg;
  };
  State save() const { return State{perm_, part_of_, local_, parts_, c_, y_, rg_}; }
  void restore(State s) {
    perm_ = std::move(s.perm);
    part_of_ = std::move(s.part_of);
    local_ = std::move(s.local);
    parts_ = std::move(s.parts);
    c_ = std::move(s.c);
    y_ = std::move(s.y);
    rg_ = std::move(s.rg);
    from_.clear();
    for (Part& p : parts_) p.unsplit = false;  // cut_grad_ may hold the undone round's gradients
  }

  const std::vector<Part>& parts() const { return parts_; }
  const std::vector<int>& perm() const { return perm_; }
  const MatrixXdR& values() const { return c_; }

 private:
  void relabel(int c) {
    for (long long i = parts_[c].begin; i < parts_[c].end; ++i) {
      part_of_[perm_[i]] = c;
      local_[perm_[i]] = static_cast<int>(i - parts_[c].begin);
    }
  }

  // 2-means direction (16) of the points of the segment v[0 .. m) (two_means.h).
  bool direction(const int* v, long long m, Workspace& ws) {
    const int d = d_;
    std::vector<double> mu(d, 0.0);
    for (long long i = 0; i < m; ++i)
      for (int k = 0; k < d; ++k) mu[k] += X_(v[i], k);
    for (int k = 0; k < d; ++k) mu[k] /= static_cast<double>(m);
    return two_means_direction(X_, v, m, mu.data(), opt_.kmeans_iterations, ws.km);
  }

  // grad J_S at the points of part c: c_A - x_u + alpha grad R_S (edges to other parts), centred
  // over the part (Proposition 5's <grad, 1_A> = 0; exact at the reduced optimum when beta Q = alpha R).
  void gradient(int c, const int* v, long long m, Workspace& ws) {
    const int d = d_;
    ws.grad.assign(static_cast<size_t>(m) * d, 0.0);
    const PartitionRegularizer R = opt_.partition;
    double delta[64];
    for (long long i = 0; i < m; ++i) {
      const int u = v[i];
      double* gu = ws.grad.data() + i * d;
      for (int j = 0; j < d; ++j) gu[j] = c_(c, j) - X_(u, j);
      if (R == PartitionRegularizer::L0 || opt_.alpha == 0) continue;
      for (long long s = g_.offset[u]; s < g_.offset[u + 1]; ++s) {
        const int b = part_of_[g_.nbr[s]];
        if (b == c) continue;
        for (int j = 0; j < d; ++j) delta[j] = c_(c, j) - c_(b, j);  // f(u) - f(v)
        const double w = w_[s];
        if (R == PartitionRegularizer::L1) {
          const double sw = opt_.alpha * std::sqrt(w);
          for (int j = 0; j < d; ++j) gu[j] += delta[j] > 0 ? sw : (delta[j] < 0 ? -sw : 0.0);
        } else {
          const double q = opt_.q;
          const double nq = lq_norm(delta, d, q);
          if (!(nq > 0)) continue;  // a non-differentiable edge to another part: subgradient 0
          // w^(p/2) ||D||_q^(p-q) |D_j|^(q-2) D_j  (p = 1 for TV)
          const double p = R == PartitionRegularizer::TV ? 1.0 : opt_.p;
          const double f = opt_.alpha * std::pow(w, 0.5 * p) * std::pow(nq, p - q);
          for (int j = 0; j < d; ++j)
            if (delta[j] != 0) gu[j] += f * std::pow(std::abs(delta[j]), q - 2) * delta[j];
        }
      }
    }
    std::vector<double> mean(d, 0.0);
    for (long long i = 0; i < m; ++i)
      for (int j = 0; j < d; ++j) mean[j] += ws.grad[i * d + j];
    for (int j = 0; j < d; ++j) mean[j] /= static_cast<double>(m);
    for (long long i = 0; i < m; ++i)
      for (int j = 0; j < d; ++j) ws.grad[i * d + j] -= mean[j];
  }

  // Minimum cut (or thresholding) on a scalar problem: terminal a_u (> 0: prefers B) and
  // capacity scale * cap_ on the edges inside the part; sets bit `bit` of cell for B; returns the
  // directional derivative 2 [sum_{B} -a_u + scale * alpha * cut] and adds sum |a_u| to *ref.
  double scalar_cut(int c, const int* v, long long m, Workspace& ws, int bit, bool with_edges, double scale,
                    double* ref) {
    const std::uint64_t mask = std::uint64_t(1) << bit;
    bool any_pos = false, any_neg = false;
    for (long long i = 0; i < m; ++i) {
      *ref += std::abs(ws.term[i]);
      any_pos = any_pos || ws.term[i] > 0;
      any_neg = any_neg || ws.term[i] <= 0;
    }
    if (!any_pos || !any_neg) return 0;  // everything on one side: no cut along this axis
    double deriv = 0;
    if (!with_edges || opt_.alpha == 0) {
      for (long long i = 0; i < m; ++i)
        if (ws.term[i] > 0) ws.cell[i] |= mask, deriv -= 2 * ws.term[i];
      return deriv;
    }
    // PartitionCut reads terminals per vertex: scatter into the shared per-vertex array (this
    // part's vertices only, so concurrent parts do not collide).
    for (long long i = 0; i < m; ++i) terminal_[v[i]] = ws.term[i] / scale;
    cut_.solve(v, m, part_of_.data(), c, terminal_.data(), cap_.data(), ws.cut, progress_);
    double cut = 0;
    for (long long i = 0; i < m; ++i) {
      const int u = v[i];
      const bool in_b = cut_.source_side(u);
      if (in_b) ws.cell[i] |= mask, deriv -= 2 * ws.term[i];
      for (long long s = g_.offset[u]; s < g_.offset[u + 1]; ++s) {
        const int nb = g_.nbr[s];
        if (nb > u && part_of_[nb] == c && cut_.source_side(nb) != in_b) cut += coef_[s];
      }
    }
    return deriv + 2 * opt_.alpha * scale * cut;
  }

  Split split(int c, Workspace& ws) {
    Split out;
    const Part& p = parts_[c];
    const long long m = p.size();
    if (m < 2) return out;
    const int* v = perm_.data() + p.begin;
    const int d = d_;
    gradient(c, v, m, ws);
    // Skip the cut if its input did not change since it last found nothing (l1: the centred
    // gradient depends on the signs of c_A - c_B only, so this is the common case).
    double* last = cut_grad_.data() + static_cast<size_t>(p.begin) * d;
    if (p.unsplit && std::equal(ws.grad.begin(), ws.grad.end(), last)) return out;
    std::copy(ws.grad.begin(), ws.grad.end(), last);
    ws.cell.assign(m, 0);
    ws.term.resize(m);
    double deriv = 0, ref = 0;
    const PartitionRegularizer R = opt_.partition;
    if (R == PartitionRegularizer::L0 || R == PartitionRegularizer::TV) {
      if (!direction(v, m, ws)) return out;
      for (long long i = 0; i < m; ++i) {
        double a = 0;
        for (int j = 0; j < d; ++j) a -= ws.grad[i * d + j] * ws.km.gamma[j];
        ws.term[i] = a;
      }
      // TV with q != 2: the jump of an edge costs sqrt(w) ||2 gamma||_q.
      const double scale = R == PartitionRegularizer::TV ? lq_norm(ws.km.gamma.data(), d, opt_.q) : 1.0;
      deriv = scalar_cut(c, v, m, ws, 0, true, scale, &ref);
    } else {
      // L1 (F2): d independent cuts; Differentiable (F1): d thresholdings.
      for (int j = 0; j < d; ++j) {
        for (long long i = 0; i < m; ++i) ws.term[i] = -ws.grad[i * d + j];
        deriv += scalar_cut(c, v, m, ws, j, R == PartitionRegularizer::L1, 1.0, &ref);
      }
    }
    bool varied = false;
    for (long long i = 1; i < m && !varied; ++i) varied = ws.cell[i] != ws.cell[0];
    if (!varied) return out;
    // New parts: connected components of the cells (Figure 1c), or the cells themselves (1d).
    out.sub.assign(m, -1);
    int count = 0;
    if (opt_.split_components) {
      for (long long i0 = 0; i0 < m; ++i0) {
        if (out.sub[i0] >= 0) continue;
        const std::uint64_t cell = ws.cell[i0];
        out.sub[i0] = count;
        ws.stack.assign(1, static_cast<int>(i0));
        while (!ws.stack.empty()) {
          const int u = v[ws.stack.back()];
          ws.stack.pop_back();
          for (long long j = g_.offset[u]; j < g_.offset[u + 1]; ++j) {
            const int nb = g_.nbr[j];
            if (part_of_[nb] != c) continue;
            const int l = local_[nb];
            if (out.sub[l] < 0 && ws.cell[l] == cell) {
              out.sub[l] = count;
              ws.stack.push_back(l);
            }
          }
        }
        ++count;
      }
    } else {
      std::unordered_map<std::uint64_t, int> id;
      for (long long i = 0; i < m; ++i) {
        auto it = id.find(ws.cell[i]);
        if (it == id.end()) it = id.emplace(ws.cell[i], count++).first;
        out.sub[i] = it->second;
      }
    }
    out.count = count;
    if (R == PartitionRegularizer::L0 && mean_reduced(opt_)) {
      // Exact change of J0 (the parts' values are their means): the data term drops by
      // 1/2 sum_q |A_q| ||mean_q - mean_A||^2, the newly cut edges add alpha * w.
      ws.sums.assign(static_cast<size_t>(count) * (d + 1), 0.0);
      for (long long i = 0; i < m; ++i) {
        double* s = ws.sums.data() + static_cast<size_t>(out.sub[i]) * (d + 1);
        for (int k = 0; k < d; ++k) s[k] += X_(v[i], k);
        s[d] += 1;
      }
      double gain = 0;
      for (int q = 0; q < count; ++q) {
        const double* s = ws.sums.data() + static_cast<size_t>(q) * (d + 1);
        double dd = 0;
        for (int k = 0; k < d; ++k) dd += (s[k] / s[d] - c_(c, k)) * (s[k] / s[d] - c_(c, k));
        gain += s[d] * dd;
      }
      double cut = 0;
      for (long long i = 0; i < m; ++i) {
        const int u = v[i];
        for (long long j = g_.offset[u]; j < g_.offset[u + 1]; ++j) {
          const int nb = g_.nbr[j];
          if (nb > u && part_of_[nb] == c && out.sub[local_[nb]] != out.sub[i]) cut += w_[j];
        }
      }
      out.split = -0.5 * gain + opt_.alpha * cut < 0;
    } else {
      out.split = ref > 0 && deriv < -opt_.cut_tolerance * ref;
    }
    if (!out.split) out.sub.clear();
    return out;
  }

  const MatrixXdR& X_;
  const Graph& g_;
  const CutPursuitOptions& opt_;
  int n_, d_;
  std::vector<int> perm_, part_of_, local_;
  std::vector<Part> parts_;
  std::vector<double> w_, coef_, cap_;  // per CSR slot: normalised w, R's edge coefficient, alpha * coef
  std::vector<double> wr_, wq_;         // per edge: R's and Q's weights in the energy
  std::vector<double> terminal_ = std::vector<double>(n_, 0.0);
  // Per position of perm_ (a part that is not split keeps its segment and order): the gradient
  // its last cut used (Part::unsplit).
  std::vector<double> cut_grad_ = std::vector<double>(static_cast<size_t>(n_) * d_, 0.0);
  PartitionCut cut_;
  Progress* progress_ = nullptr;  // of the running iterate(), polled inside the cuts
  double rp_ = 1, rq_ = 1;
  bool persistent_ = false;
  int solves_ = 0;
  double tolerance_ = opt_.pd_tolerance;  // of the reduced solves (pd_tolerance_early at first)
  MatrixXdR c_, y_;        // part values; duals of the reduced edges of rg_ (warm starts)
  std::vector<int> from_;  // after a split: the part each part came from (itself if not split)
  ReducedGraph rg_;
};

}  // namespace

void CutPursuitOptions::validate() const {
  auto finite_ge = [](double x, double lo) { return std::isfinite(x) && x >= lo; };
  require(finite_ge(alpha, 0), "alpha must be a finite number >= 0, got " + std::to_string(alpha));
  require(finite_ge(beta, 0), "beta must be a finite number >= 0, got " + std::to_string(beta));
  require(finite_ge(p, 1), "p must be a finite number >= 1, got " + std::to_string(p));
  require(std::isfinite(q) && q >= p, "q must be finite and q >= p, got q = " + std::to_string(q) + ", p = " + std::to_string(p));
  require(partition != PartitionRegularizer::TV || q > 1, "the TV partition regulariser needs q > 1 (q = 1 is L1)");
  require(partition != PartitionRegularizer::Differentiable || p > 1,
          "the Differentiable partition regulariser needs p > 1 (p = 1 is L1 or TV)");
  require(finite_ge(reduced_p, 1), "reduced_p must be a finite number >= 1, got " + std::to_string(reduced_p));
  require(std::isfinite(reduced_q) && reduced_q >= reduced_p,
          "reduced_q must be finite and reduced_q >= reduced_p, got reduced_q = " + std::to_string(reduced_q));
  require(reduced != ReducedRegularizer::TV || reduced_q > 1, "the TV reduced regulariser needs reduced_q > 1");
  require(std::isfinite(precond_a) && precond_a >= 0 && precond_a <= 2, "precond_a must be in [0, 2]");
  require(finite_ge(pd_tolerance, 0), "pd_tolerance must be a finite number >= 0");
  require(finite_ge(pd_tolerance_early, 0), "pd_tolerance_early must be a finite number >= 0");
  require(pd_energy_every >= 1 && pd_energy_every <= 1000, "pd_energy_every must be in [1, 1000]");
  require(pd_max_iterations >= 1 && pd_max_iterations <= 10000000, "pd_max_iterations must be in [1, 1e7]");
  require(max_iterations >= 0 && max_iterations <= 10000, "max_iterations must be in [0, 10000]");
  require(kmeans_iterations >= 1 && kmeans_iterations <= 1000, "kmeans_iterations must be in [1, 1000]");
  require(finite_ge(cut_tolerance, 0), "cut_tolerance must be a finite number >= 0");
  require(finite_ge(merge_tolerance, 0), "merge_tolerance must be a finite number >= 0 (0: no merge)");
  require(threads >= 0 && threads <= 1024, "threads must be in [0, 1024] (0 = all cores)");
}

ReducedProblemOptions CutPursuitOptions::reduced_options() const {
  ReducedProblemOptions r;
  switch (reduced) {
    case ReducedRegularizer::Mean: r.p = 1, r.q = 1, r.beta = 0; break;
    case ReducedRegularizer::L2: r.p = 2, r.q = 2, r.beta = beta; break;
    case ReducedRegularizer::L1: r.p = 1, r.q = 1, r.beta = beta; break;
    case ReducedRegularizer::TV: r.p = 1, r.q = reduced_q, r.beta = beta; break;
    case ReducedRegularizer::General: r.p = reduced_p, r.q = reduced_q, r.beta = beta; break;
  }
  r.solver = solver;
  r.ppd_step = ppd_step;
  r.precond_a = precond_a;
  r.tolerance = pd_tolerance;
  r.max_iterations = pd_max_iterations;
  r.energy_every = pd_energy_every;
  r.threads = threads;
  return r;
}

// Long (about 180 lines): Algorithm 1's driver, the rounds of cut, reduce, merge and the tolerance
// schedule, sharing the energy, statistics and saved states; the steps themselves are Solver's.
CutPursuitResult cut_pursuit(const MatrixXdR& P, const Graph& g, const CutPursuitOptions& opt, Progress* progress,
                             CutPursuitStats* stats) {
  opt.validate();
  const ThreadScope scope(opt.threads);  // the max-flow set-up and the orderings too
  require(P.cols() <= 64, "cut pursuit: at most 64 coordinates");
  auto t0 = Clock::now();
  CutPursuitStats local_stats;
  CutPursuitStats& st = stats ? *stats : local_stats;
  st = CutPursuitStats{};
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
  ReducedSolveStats rs;
  bool loose = opt.pd_tolerance_early > opt.pd_tolerance && !mean_reduced(opt);
  if (loose) s.set_tolerance(opt.pd_tolerance_early);
  auto tr = Clock::now();
  double J = s.reduce(threads, progress, &rs);
  st.parts.push_back(static_cast<int>(s.parts().size()));
  st.pd_iterations.push_back(rs.iterations);
  st.pd_seconds.push_back(since(tr));
  st.cut_seconds.push_back(0);
  st.merged.push_back(0);
  res.energy.push_back(J);
  bool converged = false;
  const bool merge = opt.merge_tolerance > 0 && opt.partition != PartitionRegularizer::L0 && !mean_reduced(opt);
  // Parts with equal values are one part of the solution: merge them, keep it if J does not rise
  // (the values are the size-weighted means; failing that, after a warm re-solve). Returns the
  // parts removed and updates J; adds the re-solve's iterations to *pd_its.
  auto merge_step = [&](int* pd_its) {
    Solver::State split_state = s.save();
    int merged = s.merge_equal(opt.merge_tolerance, threads, progress);
    if (merged == 0) return 0;
    double Jm = s.energy_of(s.values());
    if (!(Jm <= J)) {
      Jm = s.resolve(threads, progress, &rs);
      *pd_its += rs.iterations;
    }
    if (Jm <= J) {
      J = Jm;
      return merged;
    }
    s.restore(std::move(split_state));
    ++st.merge_rejected;
    return 0;
  };
  // Early rounds at pd_tolerance_early; then the partition is re-solved to pd_tolerance (kept
  // only if J does not rise, which it can only when alpha R != beta Q) and the rounds go on.
  auto tighten = [&] {
    loose = false;
    s.set_tolerance(opt.pd_tolerance);
    Solver::State before = s.save();
    auto t = Clock::now();
    const double Jt = s.resolve(threads, progress, &rs);
    if (Jt <= J)
      J = Jt;
    else
      s.restore(std::move(before));
    res.energy.back() = J;
    st.pd_iterations.back() += rs.iterations;
    st.pd_seconds.back() += since(t);
  };
  for (int it = 0; it < opt.max_iterations; ++it) {
    if (progress)
      progress->report(cut_pursuit_percent(it, s.saturated_points(), n), "cut pursuit, iteration " + std::to_string(it + 1));
    Solver::State saved = s.save();
    if (progress) progress->tick();
    auto tc = Clock::now();
    const int split = s.iterate(threads, progress);
    const double tcut = since(tc);
    if (split == 0) {
      if (loose) {
        tighten();
        continue;
      }
      converged = true;
      break;
    }
    tr = Clock::now();
    const double Jn = s.reduce(threads, progress, &rs);
    if (!(Jn < J) && loose) {
      s.restore(std::move(saved));
      tighten();
      continue;
    }
    if (!(Jn < J)) {
      // Within the reduced solver's round-off: no cut decreases the energy, i.e. converged.
      converged = std::abs(Jn - J) <= 1e-9 * std::abs(J);
      // No decrease: the finer partition did not lower J (possible when alpha R != beta Q, or at
      // the solver's round-off when they are equal). Undo the round and stop.
      s.restore(std::move(saved));  // the undone round does not count
      st.stalled = !converged;
      break;
    }
    J = Jn;
    int pd_its = rs.iterations;
    const int merged = merge && opt.merge_every_round ? merge_step(&pd_its) : 0;
    res.energy.push_back(J);
    st.parts.push_back(static_cast<int>(s.parts().size()));
    st.pd_iterations.push_back(pd_its);
    st.pd_seconds.push_back(since(tr));
    st.cut_seconds.push_back(tcut);
    st.merged.push_back(merged);
  }
  if (loose) tighten();  // max_iterations reached in the early rounds
  res.iterations = static_cast<int>(res.energy.size()) - 1;  // rounds kept: energy has one value more
  if (merge && !opt.merge_every_round) {
    int pd_its = 0;
    const int merged = merge_step(&pd_its);
    if (merged > 0) {
      res.energy.back() = J;
      st.parts.back() = static_cast<int>(s.parts().size());
      st.pd_iterations.back() += pd_its;
      st.merged.back() += merged;
    }
  }
  res.converged = converged;
  st.reduced_solves = s.solves();
  // Output: parts numbered by their smallest input index, values back in the input's units.
  const auto& parts = s.parts();
  const auto& perm = s.perm();
  const int C = static_cast<int>(parts.size());
  std::vector<std::pair<int, int>> first(C);
  for (int c = 0; c < C; ++c) {
    if ((c & 4095) == 0 && progress) progress->tick();
    int lo = static_cast<int>(n);
    for (long long i = parts[c].begin; i < parts[c].end; ++i) lo = std::min(lo, order[perm[i]]);
    first[c] = {lo, c};
  }
  std::sort(first.begin(), first.end());
  res.points.resize(C, P.cols());
  res.labels.assign(n, 0);
  res.sizes.resize(C);
  const MatrixXdR& c = s.values();
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int r = 0; r < C; ++r) {
    if ((r & 4095) == 0 && progress) progress->poll();
    const Part& p = parts[first[r].second];
    std::vector<int> members;
    members.reserve(p.size());
    for (long long i = p.begin; i < p.end; ++i) members.push_back(order[perm[i]]);
    std::sort(members.begin(), members.end());
    Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(P.cols());
    for (int u : members) {
      sum += P.row(u);
      res.labels[u] = r;
    }
    res.points.row(r) = opt.debias ? Eigen::RowVectorXd(sum / static_cast<double>(p.size()))
                                   : Eigen::RowVectorXd(c.row(first[r].second) * res.scale + oc.centre);
    res.sizes[r] = static_cast<int>(p.size());
  }
  if (progress) progress->check();
  if (opt.debias) st.energy_debiased = s.energy_of(s.means());
  res.seconds_solve = since(t0);
  if (progress) progress->report(100, "cut pursuit done", true);
  return res;
}

double cut_pursuit_energy(const MatrixXdR& P, const MatrixXdR& f, const Graph& g, const CutPursuitOptions& opt,
                          double scale) {
  require(f.rows() == P.rows() && f.cols() == P.cols() && g.n == P.rows(), "size mismatch");
  const int d = static_cast<int>(P.cols());
  double data = 0.5 * (f - P).squaredNorm() / (scale * scale);
  double reg = 0;
  std::vector<double> delta(d);
  for (long long e = 0; e < g.num_edges(); ++e) {
    const double w = g.w[e] * scale * scale;
    for (int j = 0; j < d; ++j) delta[j] = (f(g.dst[e], j) - f(g.src[e], j)) / scale;
    switch (opt.partition) {
      case PartitionRegularizer::L0: {
        bool diff = false;
        for (int j = 0; j < d; ++j) diff = diff || delta[j] != 0;
        if (diff) reg += w;
        break;
      }
      case PartitionRegularizer::L1: reg += std::sqrt(w) * lq_norm(delta.data(), d, 1); break;
      case PartitionRegularizer::TV: reg += std::sqrt(w) * lq_norm(delta.data(), d, opt.q); break;
      case PartitionRegularizer::Differentiable:
        reg += std::pow(w, 0.5 * opt.p) * std::pow(lq_norm(delta.data(), d, opt.q), opt.p) / opt.p;
        break;
    }
  }
  return data + opt.alpha * reg;
}

}  // namespace mf
