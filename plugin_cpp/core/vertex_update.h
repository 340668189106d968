// Vertex update from filtered face normals (Liu, Lai, Zhang, Wu, Section 5).
//
// Folding-free update (30), minimised by L-BFGS (LBFGSpp) from the input vertices:
//   E(v) = - sum_tau s_tau N_tau . n_tau(v) + eta/2 ||v - v_in||^2,
//   n_tau(v) the unit normal of face tau at the current vertices, s_tau its area in the input.
// Gradient (31) as derived from (30) (the printed (31) carries an extra factor 3, see
// docs/denoising.md): for tau = (i, j, k), with S the current area and P = I - n n^T,
//   grad_{v_i} = - s_tau ((v_j - v_k) x P N_tau) / (2 S) + eta (v_i - v_i^in)   (and cyclic).
// Orthogonality update (29) of Sun et al.: E(v) = sum_tau sum_{edges (i,j) of tau} s_tau
// (N_tau . (v_i - v_j))^2 by gradient descent with the per-vertex step 1 / (6 sum_{tau > v} s_tau),
// i.e. v_i += sum_tau s_tau N_tau (N_tau . (c_tau - v_i)) / sum_tau s_tau (c_tau the barycenter).
//
// Units: coordinates are divided by the mean edge length of the input before solving, so eta is
// dimensionless. Isolated vertices stay where they are.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "common.h"
#include "range.h"
#include "graph.h"
#include "triangle_mesh.h"

namespace mf {

enum class VertexUpdateMethod { FoldingFree = 0, Orthogonality = 1 };

struct VertexUpdateOptions {
  VertexUpdateMethod method = VertexUpdateMethod::FoldingFree;
  double eta = 0.1;       ///< fidelity of (30) (dimensionless); folding-free only
  int iterations = 100;   ///< L-BFGS iterations at most (folding-free) or descent steps (orthogonality)
  int threads = 0;        ///< OpenMP threads (either method), 0 = all; the result does not depend on it
  bool unfold = false;    ///< folding-free: first turn back target normals that fold the surface (normal_unfolding.h)
  static constexpr Range kEta{1e-9, 1e6}, kIterations{0, 1000000};  ///< valid ranges
  void validate() const;  ///< throws std::invalid_argument
};

struct VertexUpdateResult {
  MatrixXdR V;                 ///< #V by 3: the updated vertices
  int iterations = 0;          ///< iterations run
  int foldovers = 0;           ///< faces whose normal turns by more than 90 degrees from the target
  int unfolded = 0;            ///< target normals turned back by unfold_normals before the update
  std::vector<double> energy;  ///< (30) or (29) in normalised units: initial, then per iteration
};

/// Moves the vertices of (V #V by 3, F #F by 3) so that the face normals follow N (#F by 3, unit
/// target normals). Throws std::invalid_argument on bad input, Cancelled on request.
/// faces_checked: the caller has already put (V, F) through mesh_topology (the denoisers' filter
/// stage does), so the connectivity is not checked again (a serial pass over the edges).
VertexUpdateResult update_vertices(const MatrixXdR& V, const MatrixX3iR& F, const Field3& N,
                                   const VertexUpdateOptions& opt = {}, Progress* progress = nullptr,
                                   bool faces_checked = false);

/// Energy (30) at X (#V by 3) and, if grad != nullptr, its gradient (#V by 3).
/// `s` (#F) are the fixed face areas, Vin the fidelity anchor.
double folding_free_energy(const MatrixXdR& X, const MatrixX3iR& F, const Field3& N, const Eigen::VectorXd& s,
                           const MatrixXdR& Vin, double eta, MatrixXdR* grad = nullptr);

/// Number of faces of (V, F) whose normal n satisfies n . N_target < 0 (zero-area faces do not count).
int count_foldovers(const MatrixXdR& V, const MatrixX3iR& F, const Field3& N_target);

}  // namespace mf
