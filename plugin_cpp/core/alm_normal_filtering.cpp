#include "alm_normal_filtering.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "memory_guard.h"
#include "parallel_chunks.h"
#include "working_mesh.h"
#include "threads.h"

namespace mf {
namespace {

/// Row i of a row-major sparse matrix (outer/inner/val) times a #cols by 3 row-major field X,
/// into y[0..2]: the terms added in storage order, as Eigen's row product would (bit for bit).
inline void row_times3(const int* outer, const int* inner, const double* val, const double* X, Eigen::Index i,
                       double* y) {
  double y0 = 0, y1 = 0, y2 = 0;
  for (int k = outer[i]; k < outer[i + 1]; ++k) {
    const double v = val[k];
    const double* x = X + 3 * static_cast<Eigen::Index>(inner[k]);
    y0 += v * x[0];
    y1 += v * x[1];
    y2 += v * x[2];
  }
  y[0] = y0;
  y[1] = y1;
  y[2] = y2;
}

/// Y = A X for a row-major sparse A and a #cols(A) by 3 field.
void spmv3(int nt, const SparseMatrixR& A, const Field3& X, Field3& Y) {
  Y.resize(A.rows(), 3);
  for_chunks(nt, A.rows(), [&](Eigen::Index b, Eigen::Index e) {
    for (Eigen::Index i = b; i < e; ++i) row_times3(A.outerIndexPtr(), A.innerIndexPtr(), A.valuePtr(), X.data(), i, Y.row(i).data());
  });
}

/// Work arrays of pcg, kept across the outer iterations (no allocation per call).
struct CgWork {
  Field3 R, P, Q;
  explicit CgWork(Eigen::Index n) : R(n, 3), P(n, 3), Q(n, 3) {}
};

/// Jacobi-preconditioned CG on A X = B (A symmetric positive definite, #F by #F, row-major),
/// the three columns at once with their own step lengths, from X, `iters` steps. B is given row
/// by row, rhs(i, double out[3]), and never stored: its rows are made in the pass that forms the
/// initial residual. Z = dinv R is recomputed where needed rather than stored.
/// Stops early once every column's preconditioned residual norm is below `tol` times that of B.
/// Throws Cancelled (after the step) when `progress` was asked to stop.
///
/// One parallel region for the whole solve (a CG step on a 13k-face mesh is ~0.2 ms, so waking
/// threads for each of its loops cost more than the loops). The dot products are summed per
/// fixed chunk of rows (parallel_chunks.h) and every thread adds the chunk sums in chunk order
/// itself: all threads take the same decisions, and the result does not depend on their number.
template <class Rhs>
int pcg(int nt, const SparseMatrixR& A, const Eigen::VectorXd& dinv, Rhs&& rhs, Field3& X, int iters, double tol,
        Progress* progress, CgWork& w) {
  using Array6d = Eigen::Array<double, 6, 1>;
  const Eigen::Index n = A.rows(), nc = (n + kChunk - 1) / kChunk;
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const double* val = A.valuePtr();
  double* x = X.data();
  double* R = w.R.data();
  double* P = w.P.data();
  double* Q = w.Q.data();
  const double* di = dinv.data();
  // Chunk sums; each is read by all threads between the barrier after the loop that writes it
  // and the barrier after the next loop, before it is written again.
  std::vector<Array6d> init_part(static_cast<size_t>(nc));
  std::vector<Eigen::Array3d> pq_part(static_cast<size_t>(nc)), rz_part(static_cast<size_t>(nc));
  auto total = [nc](const auto& part) {
    auto s = part[0];
    for (Eigen::Index c = 1; c < nc; ++c) s += part[c];
    return s;
  };
  int its = 0;
  bool stop_requested = false;  // written by the master before a barrier, read by all after it
#pragma omp parallel num_threads(nt) if (nc > 1 && nt > 1)
  {
    // sum dinv b^2 (for the stopping test) and r . z of the initial residual.
#pragma omp for schedule(static, 1)
    for (Eigen::Index c = 0; c < nc; ++c) {
      Array6d s = Array6d::Zero();
      for (Eigen::Index i = c * kChunk, e = std::min(n, (c + 1) * kChunk); i < e; ++i) {
        double bi[3], ax[3];
        rhs(i, bi);
        row_times3(outer, inner, val, x, i, ax);
        for (int k = 0; k < 3; ++k) {
          s[k] += di[i] * (bi[k] * bi[k]);
          const double r = bi[k] - ax[k], z = di[i] * r;
          R[3 * i + k] = r;
          P[3 * i + k] = z;
          s[3 + k] += r * z;
        }
      }
      init_part[c] = s;
    }
    const Array6d init = total(init_part);
    const Eigen::Array3d stop = (tol * tol) * init.head<3>() + 1e-300;
    Eigen::Array3d rz = init.tail<3>();
    int it = 0;
    for (; it < iters; ++it) {
      if ((rz.abs() <= stop).all()) break;
#pragma omp master
      if (progress && progress->poll()) stop_requested = true;
#pragma omp for schedule(static, 1)
      for (Eigen::Index c = 0; c < nc; ++c) {
        double s0 = 0, s1 = 0, s2 = 0;
        for (Eigen::Index i = c * kChunk, e = std::min(n, (c + 1) * kChunk); i < e; ++i) {
          double* q = Q + 3 * i;
          const double* pi = P + 3 * i;
          row_times3(outer, inner, val, P, i, q);
          s0 += pi[0] * q[0];
          s1 += pi[1] * q[1];
          s2 += pi[2] * q[2];
        }
        pq_part[c] = Eigen::Array3d(s0, s1, s2);
      }
      const Eigen::Array3d pq = total(pq_part);
      Eigen::Array3d a;
      for (int k = 0; k < 3; ++k) a[k] = pq[k] > 0 ? rz[k] / pq[k] : 0.0;
      const double a0 = a[0], a1 = a[1], a2 = a[2];
#pragma omp for schedule(static, 1)
      for (Eigen::Index c = 0; c < nc; ++c) {
        double s0 = 0, s1 = 0, s2 = 0;  // scalars, not an indexed array: they stay in registers
        for (Eigen::Index i = c * kChunk, e = std::min(n, (c + 1) * kChunk); i < e; ++i) {
          double* xi = x + 3 * i;
          double* ri = R + 3 * i;
          const double* pi = P + 3 * i;
          const double* qi = Q + 3 * i;
          xi[0] += a0 * pi[0];
          xi[1] += a1 * pi[1];
          xi[2] += a2 * pi[2];
          ri[0] -= a0 * qi[0];
          ri[1] -= a1 * qi[1];
          ri[2] -= a2 * qi[2];
          s0 += ri[0] * (di[i] * ri[0]);
          s1 += ri[1] * (di[i] * ri[1]);
          s2 += ri[2] * (di[i] * ri[2]);
        }
        rz_part[c] = Eigen::Array3d(s0, s1, s2);
      }
      const Eigen::Array3d rz_new = total(rz_part);
      if (stop_requested) {  // the step is complete: X is a valid iterate
        ++it;
        break;
      }
      Eigen::Array3d b;
      for (int k = 0; k < 3; ++k) b[k] = rz[k] > 0 ? rz_new[k] / rz[k] : 0.0;
      if (it + 1 < iters) {
#pragma omp for schedule(static, 1)
        for (Eigen::Index c = 0; c < nc; ++c) {
          const double b0 = b[0], b1 = b[1], b2 = b[2];
          for (Eigen::Index i = c * kChunk, e = std::min(n, (c + 1) * kChunk); i < e; ++i) {
            double* pi = P + 3 * i;
            const double* ri = R + 3 * i;
            pi[0] = di[i] * ri[0] + b0 * pi[0];
            pi[1] = di[i] * ri[1] + b1 * pi[1];
            pi[2] = di[i] * ri[2] + b2 * pi[2];
          }
        }
      }
      rz = rz_new;
    }
#pragma omp master
    its = it;
  }
  if (progress) progress->check();
  return its;
}

Eigen::VectorXd weights_from(const Field3& g) {
  Eigen::VectorXd w(g.rows());
  for (Eigen::Index m = 0; m < g.rows(); ++m) {
    const double n2 = g.row(m).squaredNorm();
    w[m] = std::exp(-n2 * n2);
  }
  return w;
}

Eigen::VectorXd dynamic_weights_of(int nt, const AlmProblem& pb, const Field3& N) {
  Field3 g;
  spmv3(nt, *pb.C, N, g);
  return weights_from(g);
}

NormalFilterResult run_alm(const AlmProblem& pb, const Field3& Nin, double alpha, double r, bool dyn, int K,
                           double eps, int cg_iters, double cg_tol, int nt, Progress* progress, const char* stage) {
  const SparseMatrixR& B = *pb.B;
  const Eigen::Index nf = Nin.rows(), m = B.rows();
  // S-weighted form of (26): (r B^T Mu B + alpha S) N = B^T Mu (r p + lambda) + alpha S Nin.
  // Mu B lives only inside this statement (one copy of B less at the peak: dragon 1,178 -> 1,045 MB).
  const SparseMatrixR BtMu = SparseMatrixR(pb.mu.asDiagonal() * B).transpose();
  SparseMatrixR A = BtMu * B;
  A *= r;
  {
    SparseMatrixR D(nf, nf);
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(nf);
    for (Eigen::Index f = 0; f < nf; ++f) t.emplace_back(f, f, alpha * pb.area[f]);
    D.setFromTriplets(t.begin(), t.end());
    A += D;
  }
  A.makeCompressed();
  Eigen::VectorXd dinv = A.diagonal().cwiseInverse();
  const Field3 SNin = (alpha * pb.area).asDiagonal() * Nin;

  NormalFilterResult res;
  Field3 N = Nin, Nprev = Field3::Zero(nf, 3);  // N^{-1} = 0
  // The multipliers and r p + lambda, the line field the right-hand side of (26) is made of (p
  // itself is not needed).
  Field3 lambda = Field3::Zero(m, 3), rp_lambda = Field3::Zero(m, 3);
  CgWork work(nf);
  Eigen::VectorXd w = dyn ? dynamic_weights_of(nt, pb, Nin) : Eigen::VectorXd::Ones(m), wnext;
  const double norm_scale = std::sqrt(pb.area.sum());
  const int* bo = B.outerIndexPtr();
  const int* bi = B.innerIndexPtr();
  const double* bv = B.valuePtr();
  const int* to = BtMu.outerIndexPtr();
  const int* ti = BtMu.innerIndexPtr();
  const double* tv = BtMu.valuePtr();
  for (int k = 0; k < K; ++k) {
    if (progress) progress->report(static_cast<int>(100.0 * k / K), stage);
    // N-subproblem (26) by CG from the previous iterate, then projection onto the unit sphere.
    pcg(
        nt, A, dinv,
        [&](Eigen::Index f, double* out) {
          row_times3(to, ti, tv, rp_lambda.data(), f, out);
          for (int c = 0; c < 3; ++c) out[c] += SNin(f, c);
        },
        N, cg_iters, cg_tol, progress, work);
    // Projection, with the change against N^{k-1} and the fidelity term in the same pass.
    const Eigen::Array3d face_sums = sum_chunks(nt, nf, [&](Eigen::Index b0, Eigen::Index e0) {
      double d = 0, fid = 0;
      for (Eigen::Index f = b0; f < e0; ++f) {
        const double len = N.row(f).norm();
        if (len > 0 && std::isfinite(len)) N.row(f) /= len;
        else N.row(f) = Nin.row(f);
        d += pb.area[f] * (N.row(f) - Nprev.row(f)).squaredNorm();
        fid += pb.area[f] * (N.row(f) - Nin.row(f)).squaredNorm();
        Nprev.row(f) = N.row(f);
      }
      return Eigen::Array3d(d, fid, 0);
    });
    // Weights (21) of N^k for the next iteration (the model (32) has its own weight operator).
    const bool own_weights = dyn && pb.C != pb.B;
    if (own_weights) wnext = dynamic_weights_of(nt, pb, N);
    // p-subproblem (27)-(28): p_l = max(0, 1 - w_l / (r |xi_l|)) xi_l, xi = grad2 N - lambda / r,
    // with grad2 N made row by row.
    const Eigen::Array3d line_sums = sum_chunks(nt, m, [&](Eigen::Index b0, Eigen::Index e0) {
      double reg = 0;
      for (Eigen::Index l = b0; l < e0; ++l) {
        Eigen::RowVector3d gl;
        row_times3(bo, bi, bv, N.data(), l, gl.data());
        const Eigen::RowVector3d xi = gl - lambda.row(l) / r;
        const double nx = xi.norm(), thr = w[l] / r;
        const Eigen::RowVector3d pl = nx > thr ? Eigen::RowVector3d((1.0 - thr / nx) * xi) : Eigen::RowVector3d::Zero();
        lambda.row(l) += r * (pl - gl);  // multiplier update
        rp_lambda.row(l) = r * pl + lambda.row(l);
        const double n2 = gl.squaredNorm();
        if (dyn && !own_weights) w[l] = std::exp(-n2 * n2);  // after its use in the shrinkage
        reg += (own_weights ? wnext[l] : w[l]) * std::sqrt(n2) * pb.mu[l];  // E(N^k), weights of N^k
      }
      return Eigen::Array3d(reg, 0, 0);
    });
    if (own_weights) w.swap(wnext);
    const double diff = std::sqrt(face_sums[0]) / norm_scale;
    res.change.push_back(diff);
    res.energy.push_back(line_sums[0] + 0.5 * alpha * face_sums[1]);
    res.iterations = k + 1;
    if (diff < eps) {
      res.converged = true;
      break;
    }
  }
  res.normals = std::move(N);
  return res;
}

// What every ALM normal filter starts from: the mesh in units of its mean edge length h, its
// operators and its face normals.
struct Prepared {
  double h = 1;
  MatrixXdR Vn;
  FaceOperators op;
  Field3 Nin;
};

Prepared prepare(const MatrixXdR& V, const MatrixX3iR& F, MeshTopology topo, unsigned operators,
                 Progress* progress) {
  Prepared p;
  p.Vn = normalised_vertices(V, F, &p.h);
  if (progress) progress->report(0, "difference operators", true);
  p.op = face_operators(p.Vn, F, std::move(topo), operators);
  p.Nin = face_normals(p.Vn, F);
  return p;
}

}  // namespace

void AlmOptions::validate(const char* who) const {
  const std::string w = std::string(who) + ": ";
  require_in(kAlpha, alpha, w + "alpha");
  require_in(kRp, r_p, w + "r_p");
  require_in(kMaxIterations, max_iterations, w + "max_iterations (K)");
  require_in(kEps, eps, w + "eps");
  require_in(kCgIterations, cg_iterations, w + "cg_iterations");
  require(std::isfinite(cg_tolerance) && cg_tolerance >= 0 && cg_tolerance < 1,
          w + "cg_tolerance must be in [0, 1)");
  require(threads >= 0, w + "threads must be >= 0 (0 = all)");
}

NormalFilterResult alm_normal_filtering(const MatrixXdR& V, const MatrixX3iR& F, const AlmOptions& opt,
                                        bool dynamic_weights, unsigned operators, const AlmModel& model,
                                        Progress* progress, const char* who) {
  opt.validate(who);
  const ThreadScope scope(opt.threads);  // the operators' assembly too
  // Coordinates near 1e-160 or 1e200: an exact power-of-two rescaling (normals do not change).
  if (const int ex = coordinate_rescale_exponent(V)) {
    NormalFilterResult r =
        alm_normal_filtering(times_pow2(V, -ex), F, opt, dynamic_weights, operators, model, progress, who);
    r.scale = std::ldexp(r.scale, ex);
    return r;
  }
  // Duplicate vertices welded and degenerate faces left out (working_mesh.h); the normals come
  // back for the input's faces.
  const WorkingMesh w = working_mesh(V, F, who);
  if (!w.identity) {
    NormalFilterResult r = alm_normal_filtering(V, w.F, opt, dynamic_weights, operators, model, progress, who);
    r.normals = input_face_normals(w, F, r.normals);
    return r;
  }
  MeshTopology topo = mesh_topology(V, F, who);  // clear messages before any work
  require_memory(denoise_memory_estimate(V.rows(), F.rows(), false), who,
                 "simplify the mesh first (pymeshlab: meshing_decimation_quadric_edge_collapse)");
  const Prepared p = prepare(V, F, std::move(topo), operators, progress);
  SparseMatrixR scratch;
  const AlmProblem pb = model(p.op, scratch);
  // `operators` and the model are declared side by side: an operator left out is a 0-by-0 matrix.
  require(pb.B->cols() == F.rows() && pb.C->cols() == F.rows(),
          std::string(who) + ": the model reads a difference operator its FaceOperatorSet does not build");
  NormalFilterResult res = run_alm(pb, p.Nin, opt.alpha, opt.r_p, dynamic_weights, opt.max_iterations, opt.eps,
                                   opt.cg_iterations, opt.cg_tolerance,
                                   scoped_threads(), progress, who);
  res.scale = p.h;
  return res;
}

}  // namespace mf
