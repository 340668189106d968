// The reduced problem (R1) of Cut Pursuit (Tenbrinck, Gaede, Burger 2019, Sections 3.3, 3.4):
// for a partition Pi = {A_1 .. A_m} of the points, with c_A in R^d per part,
//   min_c  1/2 ||P c - f0||^2 + beta Q(c),
//   Q(c) = (1/p) sum_{(A,B) in E_r} r_AB ||c_B - c_A||_q^p,   r_AB = sum_{(u,v) in E, u in A, v in B} w(u,v)^(p/2)
// (each undirected edge once), which is exactly (1/p) sum_E w^(p/2) ||f(v) - f(u)||_q^p of the
// piecewise-constant f = P c, i.e. the regulariser of (P) (Proposition 7 with the weights of (2)).
// Solved by the primal-dual method (PD) or its diagonally preconditioned form (PPD).
// See docs/cut_pursuit.md for the formulas and the corrections to the printed text.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "common.h"
#include "graph.h"

namespace mf {

/// The reduced graph G_r of a partition (Section 3.3, Figure 2).
struct ReducedGraph {
  int m = 0, d = 0;
  std::vector<double> size;      ///< m: |A|
  MatrixXdR sum;                 ///< m by d: P^* f0, the sum of the points of each part
  double data_const = 0;         ///< 1/2 sum_u ||f0(u) - mean_A(u)||^2
  std::vector<int> src, dst;     ///< reduced edges, src < dst
  std::vector<double> weight;    ///< per reduced edge: sum of the first weight function
  std::vector<double> weight2;   ///< per reduced edge: sum of the second one (if given)
  std::vector<long long> offset; ///< m + 1: CSR of the incident reduced edges of each part
  std::vector<int> incident;     ///< reduced edge ids, grouped by part
  long long num_edges() const { return static_cast<long long>(src.size()); }
  /// The mean of part A.
  Eigen::RowVectorXd mean(int a) const { return sum.row(a) / size[a]; }
};

/// Reduced graph of the partition `part` (#P values in [0, m), every part non-empty) of the rows
/// of X over graph g, with `edge_weight` (one value per undirected edge of g, e.g. w^(p/2)) summed
/// over the edges between two parts, and optionally a second weight function summed the same way.
/// Deterministic (sums in edge order).
ReducedGraph build_reduced_graph(const MatrixXdR& X, const Graph& g, const std::vector<int>& part, int m,
                                 const std::vector<double>& edge_weight,
                                 const std::vector<double>* edge_weight2 = nullptr, int threads = 0, Progress* progress = nullptr);

/// The expansion operator P of Lemma 6: row u of the result is c.row(part[u]).
MatrixXdR expand(const MatrixXdR& c, const std::vector<int>& part);

enum class ReducedSolver {
  PD,   ///< Chambolle-Pock with over-relaxation theta, tau = sigma = 1 / ||K|| (power iteration)
  PPD,  ///< diagonal preconditioning (Pock-Chambolle 2011), Section 3.4
};

/// How PPD sets the primal steps (see docs/cut_pursuit.md).
enum class PpdStep {
  Scaled,   ///< PC11 Lemma 2 on the size-scaled variable sqrt|A| c_A (provably convergent)
  Printed,  ///< the paper's tau_A = |A| / sum_B K_AB^(2-a), sigma_e = 1 / (2 K_e^a)
};

struct ReducedProblemOptions {
  double p = 1, q = 1;     ///< exponents of Q, q >= p >= 1, finite
  double beta = 1;         ///< >= 0; 0 gives the means (no iteration)
  ReducedSolver solver = ReducedSolver::PPD;
  PpdStep ppd_step = PpdStep::Scaled;
  double precond_a = 1;    ///< the exponent a in [0, 2] of (30)
  double theta = 1;        ///< over-relaxation in (0, 1]
  double tolerance = 1e-5; ///< stop when |E_k - E_{k-1}| <= tolerance * |E_k| (Section 4.2)
  int max_iterations = 10000;
  /// Also stop once the energy is <= this (benchmarks: iterations to a given accuracy).
  double target_energy = -std::numeric_limits<double>::infinity();
  /// Evaluate the energy (for the stopping test and the best iterate) only at iterations k - 1
  /// and k, k a multiple of this (and at the last); 1: every iteration.
  int energy_every = 1;
  int power_iterations = 100;  ///< PD only: power iteration for ||K||
  int threads = 0;             ///< OpenMP threads, 0 = all; the result does not depend on it
  void validate() const;
};

struct ReducedSolveStats {
  int iterations = 0;
  bool converged = false;  ///< the relative energy change fell below the tolerance
  double energy = 0;       ///< the energy of the returned c
  double seconds = 0;
  double operator_norm = 0;  ///< PD: the estimate of ||K||
};

/// Energy 1/2 ||P c - f0||^2 + beta Q(c) with Q built from `weight` (rg.weight if null).
double reduced_energy(const ReducedGraph& rg, const MatrixXdR& c, double p, double q, double beta,
                      const std::vector<double>* weight = nullptr);

/// Solves the reduced problem with rg.weight as r_AB. `c` (m by d) is the start and gets the
/// solution: the iterate with the lowest energy seen (so the result is never worse than the
/// start). Progress is reported every few hundred iterations from the calling thread.
/// `dual` (optional, in/out): the PD / PPD dual variable, one row per reduced edge in the
/// orientation c_dst - c_src (per unit of k_e = r_e^(1/p)); used as the start if it has rg's
/// shape (a warm start, e.g. from the previous partition), and set to the last iterate's.
ReducedSolveStats solve_reduced(const ReducedGraph& rg, const ReducedProblemOptions& opt, MatrixXdR& c,
                                Progress* progress = nullptr, MatrixXdR* dual = nullptr);

}  // namespace mf
