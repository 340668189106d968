#include "l0_denoising.h"

#include <omp.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "sparse_ldlt.h"
#include "threads.h"

namespace mf {
namespace {

using Coefficients = Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>;

constexpr const char* kWho = "l0 denoising";

/// Number of schedule steps: beta_0 kappa^k < beta_max, by the same repeated product as the loop.
long long schedule_steps(double beta_0, double beta_max, double kappa, long long cap) {
  long long k = 0;
  for (double b = beta_0; b < beta_max && k <= cap; b *= kappa) ++k;
  return k;
}

/// Coefficients of every stencil at the positions P (rows independent: any thread count gives
/// the same bits).
void edge_coefficients(int nt, const L0Stencils& st, const MatrixXdR& P, Coefficients& C) {
  const Eigen::Index m = st.vertex.rows();
  C.resize(m, 4);
#pragma omp parallel for schedule(static) num_threads(nt) if (nt > 1 && m > 4096)
  for (Eigen::Index r = 0; r < m; ++r) {
    const Eigen::Vector3d p1 = P.row(st.vertex(r, 0)), p2 = P.row(st.vertex(r, 1)), p3 = P.row(st.vertex(r, 2)),
                          p4 = P.row(st.vertex(r, 3));
    C.row(r) = l0_edge_coefficients(p1, p2, p3, p4).transpose();
  }
}

/// Mean interior dihedral angle, pi minus the angle between the two face normals (pi on a flat
/// hinge), over the interior edges (serial sum in edge order).
double mean_dihedral(const MatrixXdR& P, const MatrixX3iR& F, const MeshTopology& topo) {
  auto normal = [&](int f) {
    const Eigen::Vector3d a = P.row(F(f, 0)), b = P.row(F(f, 1)), c = P.row(F(f, 2));
    return Eigen::Vector3d((b - a).cross(c - a));
  };
  double sum = 0;
  long long n = 0;
  for (int e = 0; e < topo.num_edges; ++e) {
    if (topo.is_boundary_edge(e)) continue;
    const Eigen::Vector3d n0 = normal(topo.edge_faces(e, 0)), n1 = normal(topo.edge_faces(e, 1));
    sum += M_PI - std::atan2(n0.cross(n1).norm(), n0.dot(n1));  // atan2: accurate near 0 and pi
    ++n;
  }
  return n > 0 ? sum / static_cast<double>(n) : 0.0;
}

/// A = I + alpha R^T R + beta D^T D with a pattern fixed once (all 4 x 4 stencil blocks and the
/// diagonal), so the ordering and symbolic analysis of the factorisation are done once; values
/// are refilled each step, every slot summing its terms in a fixed order.
struct SystemMatrix {
  Eigen::SparseMatrix<double> A;  // column-major, symmetric, both triangles stored
  std::vector<int> block_slot;    // 16 per stencil: slot of (vertex a, vertex b), a-major
  std::vector<int> diag_slot;     // per vertex
  // The entries 16 r + 4 a + b that add into each slot, ascending (the order of a serial loop
  // over the stencils), so that fill() can run by slots on threads with that loop's bits.
  std::vector<int> into_at, into;
  std::vector<char> is_diag;

  // The pattern column by column from the stencils at each vertex (what setFromTriplets of all
  // 16 m entries gives, sorted, without sorting 16 m triplets: a third of the set-up on igea).
  SystemMatrix(const L0Stencils& st, int nv) {
    const Eigen::Index m = st.vertex.rows();
    std::vector<int> at(nv + 1, 0), of(static_cast<size_t>(4 * m));  // stencil entries r*4+b by vertex
    for (Eigen::Index r = 0; r < m; ++r)
      for (int b = 0; b < 4; ++b) ++at[st.vertex(r, b) + 1];
    for (int v = 0; v < nv; ++v) at[v + 1] += at[v];
    {
      std::vector<int> next(at.begin(), at.end() - 1);
      for (Eigen::Index r = 0; r < m; ++r)
        for (int b = 0; b < 4; ++b) of[next[st.vertex(r, b)]++] = static_cast<int>(4 * r + b);
    }
    std::vector<int> outer(nv + 1, 0), inner, pos(nv, -1), rows;
    inner.reserve(static_cast<size_t>(8 * m + nv));
    diag_slot.resize(nv);
    block_slot.resize(static_cast<size_t>(16 * m));
    for (int j = 0; j < nv; ++j) {
      rows.assign(1, j);
      pos[j] = 0;
      for (int k = at[j]; k < at[j + 1]; ++k)
        for (int a = 0; a < 4; ++a) {
          const int i = st.vertex(of[k] / 4, a);
          if (pos[i] < 0) {
            pos[i] = 0;
            rows.push_back(i);
          }
        }
      std::sort(rows.begin(), rows.end());
      for (size_t k = 0; k < rows.size(); ++k) pos[rows[k]] = static_cast<int>(inner.size() + k);
      diag_slot[j] = pos[j];
      for (int k = at[j]; k < at[j + 1]; ++k) {  // entry (vertex a, vertex b = j) of stencil r
        const int r = of[k] / 4, b = of[k] % 4;
        for (int a = 0; a < 4; ++a) block_slot[16 * static_cast<size_t>(r) + 4 * a + b] = pos[st.vertex(r, a)];
      }
      inner.insert(inner.end(), rows.begin(), rows.end());
      outer[j + 1] = static_cast<int>(inner.size());
      for (int i : rows) pos[i] = -1;
    }
    const size_t nnz = inner.size();
    into_at.assign(nnz + 1, 0);
    for (int slot : block_slot) ++into_at[slot + 1];
    for (size_t k = 0; k < nnz; ++k) into_at[k + 1] += into_at[k];
    into.resize(block_slot.size());
    {
      std::vector<int> next(into_at.begin(), into_at.end() - 1);
      for (size_t k = 0; k < block_slot.size(); ++k) into[next[block_slot[k]]++] = static_cast<int>(k);
    }
    is_diag.assign(nnz, 0);
    for (int slot : diag_slot) is_diag[slot] = 1;
    const std::vector<double> zeros(nnz, 0.0);
    A = Eigen::Map<const Eigen::SparseMatrix<double>>(nv, nv, static_cast<Eigen::Index>(inner.size()), outer.data(),
                                                      inner.data(), zeros.data());
    A.makeCompressed();
  }

  void fill(const Coefficients& C, double alpha, double beta, int nt) {
    static const double rr[4] = {1, -1, 1, -1};
    double* val = A.valuePtr();
    const Eigen::Index nnz = A.nonZeros();
#pragma omp parallel for schedule(static) num_threads(nt) if (nt > 1 && nnz > 65536)
    for (Eigen::Index slot = 0; slot < nnz; ++slot) {
      double v = is_diag[slot] ? 1.0 : 0.0;
      for (int k = into_at[slot]; k < into_at[slot + 1]; ++k) {
        const int r = into[k] / 16, a = (into[k] / 4) % 4, b = into[k] % 4;
        v += beta * C(r, a) * C(r, b) + alpha * rr[a] * rr[b];
      }
      val[slot] = v;
    }
  }
};

}  // namespace

void L0DenoiseOptions::validate() const {
  const std::string w = std::string(kWho) + ": ";
  require_in(kLambda, lambda, w + "lambda (0 = automatic 0.02 x mean dihedral angle)");
  require_in(kBeta, beta_0, w + "beta_0");
  require_in(kBeta, beta_max, w + "beta_max");
  require(beta_max > beta_0, w + "beta_max must be larger than beta_0");
  require_in(kKappa, kappa, w + "kappa (beta grows by kappa each step)");
  require_in(kAlpha0, alpha_0, w + "alpha_0 (0 = automatic 0.1 x mean dihedral angle)");
  require(threads >= 0, w + "threads must be >= 0 (0 = all)");
  // The ranges bound the schedule: at most log(1e24) / log(1.01) = 5554 steps (beta 1e-12 to
  // 1e12 by kappa 1.01), so no step count needs refusing (test L0Denoise.ScheduleAtTheRangesEnds).
}

long long l0_schedule_steps(const L0DenoiseOptions& opt) {
  return schedule_steps(opt.beta_0, opt.beta_max, opt.kappa, 1LL << 40);
}

Eigen::Vector4d l0_edge_coefficients(const Eigen::Vector3d& p1, const Eigen::Vector3d& p2, const Eigen::Vector3d& p3,
                                     const Eigen::Vector3d& p4) {
  const Eigen::Vector3d e = p3 - p1;
  const double l2 = e.squaredNorm();
  const double s123 = 0.5 * (p2 - p1).cross(p3 - p1).norm();
  const double s134 = 0.5 * (p3 - p1).cross(p4 - p1).norm();
  const double s = s123 + s134;
  // A hinge without length or width has no plane to compare with: no constraint this step.
  if (!(l2 > 0) || !(s > 1e-14 * l2) || !std::isfinite(s)) return Eigen::Vector4d::Zero();
  // t2, t4: positions of p2, p4 projected onto the edge (0 at p1, 1 at p3); q_perp = q - (1-t) p1 - t p3.
  const double t2 = (p2 - p1).dot(e) / l2, t4 = (p4 - p1).dot(e) / l2;
  const double w2 = s134 / s, w4 = s123 / s;
  return Eigen::Vector4d(-(w2 * (1 - t2) + w4 * (1 - t4)), w2, -(w2 * t2 + w4 * t4), w4);
}

L0Stencils l0_stencils(const MeshTopology& topo, const MatrixX3iR& F) {
  L0Stencils st;
  int m = 0;
  for (int e = 0; e < topo.num_edges; ++e) m += topo.is_boundary_edge(e) ? 0 : 1;
  st.edge.reserve(m);
  st.vertex.resize(m, 4);
  auto opposite = [&](int f, int e) {
    for (int k = 0; k < 3; ++k)
      if (topo.face_edges(f, k) == e) return F(f, k);  // local edge k is opposite local vertex k
    return -1;
  };
  int r = 0;
  for (int e = 0; e < topo.num_edges; ++e) {
    if (topo.is_boundary_edge(e)) continue;
    st.edge.push_back(e);
    st.vertex.row(r++) << topo.edges(e, 0), opposite(topo.edge_faces(e, 0), e), topo.edges(e, 1),
        opposite(topo.edge_faces(e, 1), e);
  }
  return st;
}

Eigen::SparseMatrix<double, Eigen::RowMajor> l0_edge_operator(const MatrixXdR& V, const MatrixX3iR& F) {
  const MeshTopology topo = mesh_topology(V, F, "l0 edge operator");
  const L0Stencils st = l0_stencils(topo, F);
  Coefficients C;
  edge_coefficients(1, st, V, C);
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<size_t>(4 * C.rows()));
  for (Eigen::Index r = 0; r < C.rows(); ++r)
    for (int a = 0; a < 4; ++a) t.emplace_back(static_cast<int>(r), st.vertex(r, a), C(r, a));
  Eigen::SparseMatrix<double, Eigen::RowMajor> D(C.rows(), V.rows());
  D.setFromTriplets(t.begin(), t.end());
  return D;
}

double mean_dihedral_angle(const MatrixXdR& V, const MatrixX3iR& F) {
  const MeshTopology topo = mesh_topology(V, F, "mean dihedral angle");
  return mean_dihedral(V, F, topo);
}

double l0_auto_lambda(const MatrixXdR& V, const MatrixX3iR& F) { return 0.02 * mean_dihedral_angle(V, F); }

L0DenoiseResult l0_denoise(const MatrixXdR& V, const MatrixX3iR& F, const L0DenoiseOptions& opt, Progress* progress) {
  opt.validate();
  // The set-up takes a few tenths of a second on large meshes: a tick after each part of it.
  auto tick = [progress] {
    if (progress) progress->report(0, kWho);
  };
  tick();
  const MeshTopology topo = mesh_topology(V, F, kWho);
  tick();
  const int nt = thread_count(opt.threads);
  const int nv = topo.num_vertices;

  L0DenoiseResult res;
  Eigen::RowVector3d centre;
  const MatrixXdR P0 = normalised_vertices(V, F, &res.scale, &centre);  // p*
  res.mean_dihedral = mean_dihedral(P0, F, topo);
  res.lambda = opt.lambda > 0 ? opt.lambda : 0.02 * res.mean_dihedral;
  res.alpha_0 = !opt.regularize ? 0.0 : (opt.alpha_0 > 0 ? opt.alpha_0 : 0.1 * res.mean_dihedral);

  const L0Stencils st = l0_stencils(topo, F);
  tick();
  const Eigen::Index m = st.vertex.rows();
  SystemMatrix sys(st, nv);
  tick();
  SparseLDLT ldlt;  // not Eigen's SimplicialLDLT: a factorisation must be cancellable
  ldlt.analyze(sys.A, progress);

  const long long steps = l0_schedule_steps(opt);
  MatrixXdR P = P0;
  Coefficients C;
  Field3 delta(m, 3);
  Eigen::MatrixXd rhs(nv, 3);
  double beta = opt.beta_0, alpha = res.alpha_0;
  for (long long k = 0; k < steps; ++k) {
    if (progress) progress->report(static_cast<int>(100.0 * k / steps), kWho);
    if (k == 0 || opt.update_operator) edge_coefficients(nt, st, P, C);
    // delta-step: the exact minimiser of beta |D_e p - delta_e|^2 + lambda [delta_e != 0] per edge.
    const double threshold = res.lambda / beta;
#pragma omp parallel for schedule(static) num_threads(nt) if (nt > 1 && m > 4096)
    for (Eigen::Index r = 0; r < m; ++r) {
      Eigen::RowVector3d y = Eigen::RowVector3d::Zero();
      for (int a = 0; a < 4; ++a) y += C(r, a) * P.row(st.vertex(r, a));
      delta.row(r) = y.squaredNorm() <= threshold ? Eigen::RowVector3d::Zero() : y;
    }
    int nonzero = 0;
    for (Eigen::Index r = 0; r < m; ++r) nonzero += delta.row(r).isZero(0) ? 0 : 1;
    // p-step: (I + alpha R^T R + beta D^T D) p = p* + beta D^T delta.
    sys.fill(C, alpha, beta, nt);
    if (!ldlt.factorize(sys.A, progress, nt))
      throw Error(std::string(kWho) + ": the factorisation of the position system failed (non-finite coefficients?)");
    rhs = P0;
    for (Eigen::Index r = 0; r < m; ++r)
      for (int a = 0; a < 4; ++a) rhs.row(st.vertex(r, a)) += (beta * C(r, a)) * delta.row(r);
    P = ldlt.solve(rhs, nt);
    if (!P.allFinite()) throw Error(std::string(kWho) + ": the position solve produced non-finite values");

    res.energy.push_back((P - P0).squaredNorm() + res.lambda * nonzero);
    res.nonzero_edges.push_back(nonzero);
    res.beta.push_back(beta);
    res.iterations = static_cast<int>(k + 1);
    beta *= opt.kappa;
    alpha *= 0.5;
  }

  res.V = (P * res.scale).rowwise() + centre;
  for (int i = 0; i < nv; ++i)
    if (topo.vertex_valence[i] == 0) res.V.row(i) = V.row(i);  // isolated: exactly as given
  return res;
}

}  // namespace mf
