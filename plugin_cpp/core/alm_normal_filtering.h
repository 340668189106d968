// The augmented Lagrangian method of Algorithm 1 (Liu, Lai, Zhang, Wu, Section 4.2) for face-normal
// models of the form
//   min_{|N_tau| = 1}  sum_m w_m |(B N)_m| mu_m + alpha/2 sum_tau s_tau |N_tau - Nin_tau|^2,
// with w_m = exp(-|(C N)_m|^4) recomputed from N^k after every iteration (or w = 1). w-HO
// (high_order_normal_filtering.h), the l1-Laplacian model (laplacian_normal_filtering.h) and TV
// (tv_normal_filtering.h) differ only in B, mu and C. See docs/denoising.md for the formulas.
//
// Units: all lengths are divided by the mean edge length h of the input mesh (areas by h^2)
// before solving, so alpha and r_p are dimensionless and the defaults do not depend on the
// mesh's scale. (In absolute units alpha_abs = alpha / h, r_p is unchanged.)
#pragma once

#include <Eigen/Core>
#include <functional>

#include "common.h"
#include "face_operators.h"
#include "normal_filter_result.h"
#include "range.h"

namespace mf {

/// The options Algorithm 1 takes, whatever the model.
struct AlmOptions {
  double alpha = 10.0;         ///< fidelity weight (dimensionless); larger keeps more of the input
  double r_p = 3.0;            ///< augmented Lagrangian penalty (dimensionless)
  int max_iterations = 100;    ///< K: outer iterations at most
  double eps = 1e-4;           ///< stop when ||N^k - N^{k-1}||_V / ||N^k||_V < eps
  int cg_iterations = 10;      ///< (Jacobi-preconditioned) CG iterations per N-subproblem (26), at most
  double cg_tolerance = 0;     ///< CG also stops when its relative (preconditioned) residual is below this
  int threads = 0;             ///< threads, 0 = all; the result does not depend on it
  // Valid ranges (validate() and the filter declarations).
  static constexpr Range kAlpha{1e-6, 1e6}, kRp{1e-6, 1e6}, kMaxIterations{1, 100000}, kEps{0, 1},
      kCgIterations{1, 10000};
  /// Throws std::invalid_argument naming `who` and the bad value.
  void validate(const char* who) const;
};

/// The model: B (m by #F), the measure mu (m) of its rows, C (m by #F) whose rows give the
/// dynamic weights, and the face areas s (#F). B and C may be the same matrix.
struct AlmProblem {
  const SparseMatrixR* B;
  Eigen::VectorXd mu;
  const SparseMatrixR* C;
  Eigen::VectorXd area;
};

/// Builds the model from the operators of the normalised mesh (a matrix it makes goes in scratch).
using AlmModel = std::function<AlmProblem(const FaceOperators& op, SparseMatrixR& scratch)>;

/// Checks the mesh (mesh_topology) and its memory, normalises it by its mean edge length, builds
/// the operators the model reads (`operators`, a FaceOperatorSet) and the model, and runs
/// Algorithm 1 from the input's face normals. `who` names the filter in messages and progress.
/// Throws std::invalid_argument, Cancelled.
NormalFilterResult alm_normal_filtering(const MatrixXdR& V, const MatrixX3iR& F, const AlmOptions& opt,
                                        bool dynamic_weights, unsigned operators, const AlmModel& model,
                                        Progress* progress, const char* who);

}  // namespace mf
