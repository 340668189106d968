#include "vertex_update.h"

#include <Eigen/Geometry>
#include <LBFGS.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "normal_unfolding.h"
#include "parallel_chunks.h"
#include "threads.h"
#include "vertex_corners.h"

namespace mf {
namespace {

using Vec3 = Eigen::Vector3d;

// Face term of (30), -s N . n, and its gradient at the face's three corners (g[3 k + c]: corner
// k, coordinate c, to be subtracted); false (and nothing) for a face of zero area at X.
inline bool face_term(const double* X, const MatrixX3iR& F, const Field3& N, const Eigen::VectorXd& s, Eigen::Index f,
                      double* term, double* g) {
  const int i = F(f, 0), j = F(f, 1), k = F(f, 2);
  const Eigen::Map<const Vec3> vi(X + 3 * i), vj(X + 3 * j), vk(X + 3 * k);
  const Vec3 c = (vj - vi).cross(vk - vi);
  const double len = c.norm();
  if (!(len > 0)) return false;
  const Vec3 n = c / len, Nt = N.row(f).transpose();
  if (g) {
    const Vec3 pn = (Nt - Nt.dot(n) * n) * (s[f] / len);  // s P N / |c|
    Eigen::Map<Vec3> gi(g), gj(g + 3), gk(g + 6);
    gi = (vj - vk).cross(pn);
    gj = (vk - vi).cross(pn);
    gk = (vi - vj).cross(pn);
  }
  *term = s[f] * Nt.dot(n);
  return true;
}

// Evaluator of (30) and its gradient on raw row-major #V by 3 arrays. The face terms are made in
// parallel and the gradient gathered per vertex over its corners in increasing face order, the
// order a sequential scatter over the faces adds them in, and the two sums run sequentially: the
// result is the same bit for bit for any number of threads.
struct FoldingFreeEnergy {
  const MatrixX3iR& F;
  const Field3& N;
  const Eigen::VectorXd& s;
  const double* Vin;
  Eigen::Index nv;
  double eta;
  int nt;
  VertexCorners corners;
  std::vector<double> term, grad;  // per face: the term, and 9 gradient entries (with a gradient)
  std::vector<char> ok;            // per face: of positive area

  FoldingFreeEnergy(const MatrixX3iR& F_, const Field3& N_, const Eigen::VectorXd& s_, const double* Vin_,
                    Eigen::Index nv_, double eta_, int nt_)
      : F(F_), N(N_), s(s_), Vin(Vin_), nv(nv_), eta(eta_), nt(nt_), corners(F_, nv_),
        term(static_cast<size_t>(F_.rows())), grad(9 * static_cast<size_t>(F_.rows())),
        ok(static_cast<size_t>(F_.rows())) {}

  double operator()(const double* X, double* G) {
    const Eigen::Index nf = F.rows();
    for_chunks(nt, nf, [&](Eigen::Index b, Eigen::Index e) {
      for (Eigen::Index f = b; f < e; ++f) ok[f] = face_term(X, F, N, s, f, &term[f], G ? grad.data() + 9 * f : nullptr);
    });
    bool degenerate = false;
    double e = 0;
    for (Eigen::Index f = 0; f < nf; ++f) {
      if (!ok[f]) degenerate = true;
      else e -= term[f];
    }
    if (G)
      for_chunks(nt, nv, [&](Eigen::Index b, Eigen::Index end) {
        for (Eigen::Index v = b; v < end; ++v) {
          double g0 = 0, g1 = 0, g2 = 0;
          for (int q = corners.start[v]; q < corners.start[v + 1]; ++q) {
            const int c = corners.corner[q];
            const double* gc = grad.data() + 9 * (c / 3) + 3 * (c % 3);
            if (!ok[c / 3]) continue;  // zero-area face: no contribution
            g0 -= gc[0];
            g1 -= gc[1];
            g2 -= gc[2];
          }
          G[3 * v] = g0 + eta * (X[3 * v] - Vin[3 * v]);
          G[3 * v + 1] = g1 + eta * (X[3 * v + 1] - Vin[3 * v + 1]);
          G[3 * v + 2] = g2 + eta * (X[3 * v + 2] - Vin[3 * v + 2]);
        }
      });
    double fid = 0;
    for (Eigen::Index a = 0; a < 3 * nv; ++a) {
      const double d = X[a] - Vin[a];
      fid += d * d;
    }
    e += 0.5 * eta * fid;
    return degenerate ? std::numeric_limits<double>::infinity() : e;
  }
};

// Energy (30) and gradient on raw row-major #V by 3 arrays (one thread).
double ff_energy(const double* X, const MatrixX3iR& F, const Field3& N, const Eigen::VectorXd& s, const double* Vin,
                 Eigen::Index nv, double eta, double* G) {
  FoldingFreeEnergy E(F, N, s, Vin, nv, eta, 1);
  return E(X, G);
}

// In fixed chunks added in order (the same value for any thread count): evaluated after every
// step, it cost as much as the step itself.
double orthogonality_energy(const MatrixXdR& X, const MatrixX3iR& F, const Field3& N, const Eigen::VectorXd& s,
                            int nt) {
  return sum_chunks(nt, F.rows(), [&](Eigen::Index b, Eigen::Index end) {
    double e = 0;
    for (Eigen::Index f = b; f < end; ++f)
      for (int k = 0; k < 3; ++k) {
        const double d = N.row(f).dot(X.row(F(f, k)) - X.row(F(f, (k + 1) % 3)));
        e += s[f] * d * d;
      }
    return e;
  });
}

struct FoldingFreeFunctor {
  FoldingFreeFunctor(FoldingFreeEnergy& e, Progress* p, int max_its, double eps)
      : energy(e), progress(p), max_iterations(max_its), epsilon(eps) {}
  FoldingFreeEnergy& energy;
  Progress* progress;
  int max_iterations;
  double epsilon;  // L-BFGS's gradient-norm target
  double best = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_x;
  double g0 = 0;  // the first gradient norm
  int evaluations = 0;  // with a gradient norm seen (progress)
  int calls = 0;        // energy evaluations
  double reached = 0;  // fraction of the run, reported before each evaluation
  // Local problems: x is the head of *frame (the free vertices), the rest of it stays fixed.
  std::vector<double>* frame = nullptr;
  std::vector<double> frame_grad;
  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& grad) {
    if (progress) progress->report(static_cast<int>(100 * std::min(1.0, reached)), "folding-free vertex update");
    double e = 0;
    ++calls;
    if (frame) {
      std::copy(x.data(), x.data() + x.size(), frame->begin());
      frame_grad.resize(frame->size());
      e = energy(frame->data(), frame_grad.data());
      std::copy(frame_grad.begin(), frame_grad.begin() + x.size(), grad.data());
    } else {
      e = energy(x.data(), grad.data());
    }
    if (progress && std::isfinite(e)) {
      const double g = grad.norm();
      if (evaluations++ == 0) g0 = g;
      // The run ends when |g| reaches epsilon (or at max_iterations): the fraction of the way
      // there on a log scale, or of the iteration budget, whichever is further.
      if (g0 > epsilon && g > 0) reached = std::max(reached, std::log(g0 / g) / std::log(g0 / epsilon));
      reached = std::max(reached, static_cast<double>(evaluations) / std::max(1, max_iterations));
    }
    if (e < best) {
      best = e;
      best_x = x;
    }
    return e;
  }
};

constexpr int kRepairRounds = 3;
// Rings of vertices around the moved ones that the local rounds also free: with none, strong noise
// (0.5-0.7 h) lost 1-4 % of mean angle error against rounds on the whole mesh (the region around a
// fold could not relax); 4 rings recover it to within 1 % (block random 0.5: 4.73 against 4.72;
// docs/denoising.md) at no measurable cost on the dragon.
constexpr int kFreeRings = 4;

// Faces of (x, F) turned by more than 90 degrees from N (zero-area faces do not count); with
// `mark`, marks their vertices.
int folded_faces(const Eigen::VectorXd& x, const MatrixX3iR& F, const Field3& N, std::vector<char>* mark) {
  const Eigen::Map<const MatrixXdR> X(x.data(), x.size() / 3, 3);
  if (mark) std::fill(mark->begin(), mark->end(), 0);
  int c = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::RowVector3d a = X.row(F(f, 1)) - X.row(F(f, 0)), b = X.row(F(f, 2)) - X.row(F(f, 0));
    if (a.cross(b).dot(N.row(f)) < 0) {
      ++c;
      if (mark)
        for (int k = 0; k < 3; ++k) (*mark)[F(f, k)] = 1;
    }
  }
  return c;
}

void grow_by_one_ring(const MatrixX3iR& F, std::vector<char>& mark) {
  std::vector<char> next = mark;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (mark[F(f, 0)] || mark[F(f, 1)] || mark[F(f, 2)])
      for (int k = 0; k < 3; ++k) next[F(f, k)] = 1;
  mark.swap(next);
}

// Every marked vertex to the mean of its one-ring neighbours (each neighbour counted once per
// face, from the positions before the move).
void move_to_neighbour_centroids(Eigen::VectorXd& x, const MatrixX3iR& F, const std::vector<char>& mark) {
  Eigen::Map<MatrixXdR> X(x.data(), x.size() / 3, 3);
  MatrixXdR sum = MatrixXdR::Zero(X.rows(), 3);
  std::vector<int> count(static_cast<size_t>(X.rows()), 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int v = F(f, k);
      if (!mark[v]) continue;
      sum.row(v) += X.row(F(f, (k + 1) % 3)) + X.row(F(f, (k + 2) % 3));
      count[v] += 2;
    }
  for (Eigen::Index v = 0; v < X.rows(); ++v)
    if (count[v] > 0) X.row(v) = sum.row(v) / count[v];
}

// The part of (30) that moves when only the marked vertices do: the faces with a marked corner
// and every vertex they use, marked ones first (the variables), then the fixed ones. The terms
// left out are constant, so minimising this over the marked vertices minimises (30) over them.
struct LocalProblem {
  std::vector<int> vertex;  // local -> global, the `free_count` marked vertices first
  Eigen::Index free_count = 0;
  MatrixX3iR F;
  Field3 N;
  Eigen::VectorXd s;
  std::vector<double> anchor, X;  // local row-major #vertex by 3: the anchor, the current positions
};

LocalProblem local_problem(const Eigen::VectorXd& x, const double* anchor, const MatrixX3iR& F, const Field3& N,
                           const Eigen::VectorXd& s, const std::vector<char>& mark) {
  LocalProblem p;
  std::vector<int> local(mark.size(), -1);
  for (size_t v = 0; v < mark.size(); ++v)
    if (mark[v]) local[v] = static_cast<int>(p.vertex.size()), p.vertex.push_back(static_cast<int>(v));
  p.free_count = static_cast<Eigen::Index>(p.vertex.size());
  std::vector<Eigen::Index> faces;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (mark[F(f, 0)] || mark[F(f, 1)] || mark[F(f, 2)]) faces.push_back(f);
  for (const Eigen::Index f : faces)
    for (int k = 0; k < 3; ++k)
      if (local[F(f, k)] < 0) local[F(f, k)] = static_cast<int>(p.vertex.size()), p.vertex.push_back(F(f, k));
  const Eigen::Index nf = static_cast<Eigen::Index>(faces.size());
  p.F.resize(nf, 3);
  p.N.resize(nf, 3);
  p.s.resize(nf);
  for (Eigen::Index i = 0; i < nf; ++i) {
    for (int k = 0; k < 3; ++k) p.F(i, k) = local[F(faces[i], k)];
    p.N.row(i) = N.row(faces[i]);
    p.s[i] = s[faces[i]];
  }
  p.anchor.resize(3 * p.vertex.size());
  p.X.resize(3 * p.vertex.size());
  for (size_t i = 0; i < p.vertex.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      p.anchor[3 * i + c] = anchor[3 * p.vertex[i] + c];
      p.X[3 * i + c] = x[3 * p.vertex[i] + c];
    }
  return p;
}
}  // namespace

void VertexUpdateOptions::validate() const {
  require(method == VertexUpdateMethod::FoldingFree || method == VertexUpdateMethod::Orthogonality,
          "vertex update: unknown method");
  require_in(kEta, eta, "vertex update: eta");
  require_in(kIterations, iterations, "vertex update: iterations");
  require(threads >= 0, "vertex update: threads must be >= 0 (0 = all)");
}

double folding_free_energy(const MatrixXdR& X, const MatrixX3iR& F, const Field3& N, const Eigen::VectorXd& s,
                           const MatrixXdR& Vin, double eta, MatrixXdR* grad) {
  if (grad) grad->resize(X.rows(), 3);
  return ff_energy(X.data(), F, N, s, Vin.data(), X.rows(), eta, grad ? grad->data() : nullptr);
}

int count_foldovers(const MatrixXdR& V, const MatrixX3iR& F, const Field3& N_target) {
  require(N_target.rows() == F.rows(), "count_foldovers: need one target normal per face");
  const Field3 n = face_normals(V, F);
  int c = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) c += n.row(f).dot(N_target.row(f)) < 0;
  return c;
}

VertexUpdateResult update_vertices(const MatrixXdR& V, const MatrixX3iR& F, const Field3& N,
                                   const VertexUpdateOptions& opt, Progress* progress, bool faces_checked) {
  opt.validate();
  if (!faces_checked) mesh_topology(V, F, "vertex update", /*reject_degenerate=*/false);
  require(N.rows() == F.rows(), "vertex update: need one target normal per face (#F by 3)");
  require(N.allFinite(), "vertex update: the target normals contain NaN or infinite values");
  double h = 1;
  Eigen::RowVector3d c;
  const MatrixXdR Vin = normalised_vertices(V, F, &h, &c);
  const Eigen::VectorXd s = face_areas(Vin, F);
  // Targets of unit length (rows of zero length contribute nothing).
  Field3 Nt = N;
  for (Eigen::Index f = 0; f < Nt.rows(); ++f) {
    const double l = Nt.row(f).norm();
    if (l > 0) Nt.row(f) /= l;
  }

  VertexUpdateResult res;
  // Folding-free only: the orthogonality update (29) cannot tell N from -N, so a flipped target
  // is no fold for it, and replacing it by its neighbours' sum only blurs it (TV and bilateral,
  // which use (29), lost up to 0.13 and 0.66 degrees on the benchmark cases when it did).
  if (opt.unfold && opt.method == VertexUpdateMethod::FoldingFree) res.unfolded = unfold_normals(Nt, F, VertexCorners(F, V.rows()), s, kUnfoldRounds, thread_count(opt.threads));
  MatrixXdR X = Vin;
  if (opt.method == VertexUpdateMethod::FoldingFree) {
    // L-BFGS on the vertices the faces use only: isolated vertices would add zero entries to
    // its vectors and change the rounding of its dot products (and its stopping test).
    std::vector<int> id(static_cast<size_t>(V.rows()), -1), used;
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k)
        if (id[F(f, k)] < 0) id[F(f, k)] = 0;
    for (Eigen::Index v = 0; v < V.rows(); ++v)
      if (id[v] == 0) id[v] = static_cast<int>(used.size()), used.push_back(static_cast<int>(v));
    const Eigen::Index nu = static_cast<Eigen::Index>(used.size());
    MatrixX3iR Fc(F.rows(), 3);
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k) Fc(f, k) = id[F(f, k)];
    MatrixXdR Vc(nu, 3);
    for (Eigen::Index i = 0; i < nu; ++i) Vc.row(i) = Vin.row(used[i]);
    // L-BFGS on `energy` from x (the free vertices' coordinates, the head of *frame if given);
    // returns the iterations run and leaves the best point seen in x. When the line search fails
    // (a poor curvature memory far from the minimum: fandisk-noisy-0.7 stopped after one step at
    // 47 degrees of error), L-BFGS restarts from the best point with an empty memory, as long
    // as each start lowers the energy and the iteration budget lasts (a failed start counts its
    // energy evaluations as iterations).
    auto minimize = [&](FoldingFreeEnergy& energy, Eigen::VectorXd& x, std::vector<double>* frame) {
      LBFGSpp::LBFGSParam<double> param;
      param.m = 6;
      param.epsilon = 1e-6 * std::sqrt(static_cast<double>(x.size() / 3));
      param.epsilon_rel = 0;
      param.past = 1;
      param.delta = 1e-10;
      param.max_linesearch = 40;
      int its = 0;
      double before = std::numeric_limits<double>::max();
      while (its < opt.iterations) {
        param.max_iterations = opt.iterations - its;
        LBFGSpp::LBFGSSolver<double> solver(param);
        FoldingFreeFunctor fun(energy, progress, opt.iterations, param.epsilon);
        fun.frame = frame;
        double fx = 0;
        bool failed = false;
        try {
          its += solver.minimize(fun, x, fx);
        } catch (const Cancelled&) {
          throw;
        } catch (const std::exception&) {
          failed = true;  // the line search could not progress
          its += std::max(1, fun.calls);
        }
        if (fun.best_x.size() == x.size()) x = fun.best_x;
        if (!failed || !(fun.best < before - 1e-12 * std::abs(before))) break;
        before = fun.best;
      }
      return std::min(its, opt.iterations);
    };
    const int nt = thread_count(opt.threads);
    FoldingFreeEnergy energy(Fc, Nt, s, Vc.data(), nu, opt.eta, nt);
    Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(Vc.data(), Vc.size());
    res.energy.push_back(ff_energy(x.data(), Fc, Nt, s, Vc.data(), nu, opt.eta, nullptr));
    if (opt.iterations > 0) {
      {
        Progress::Span span(progress, 0, 85);
        res.iterations = minimize(energy, x, nullptr);
      }
      // Not in the paper: L-BFGS can stop in a local minimum with a few faces still turned over
      // (block, sigma 0.4: up to 18 of 17,550). Their vertices move to the centroid of their
      // neighbours and L-BFGS resumes on those vertices and kFreeRings rings around them (the rest
      // fixed: the cost follows the folded region, not the mesh); a round is kept only if it folds
      // fewer.
      int folds = folded_faces(x, Fc, Nt, nullptr);
      std::vector<char> moved(static_cast<size_t>(nu));
      // Round r moves the vertices of the folded faces and r rings around them.
      for (int round = 0; round < kRepairRounds && folds > 0; ++round) {
        Eigen::VectorXd y = x;
        folded_faces(x, Fc, Nt, &moved);
        for (int r = 0; r < round; ++r) grow_by_one_ring(Fc, moved);
        move_to_neighbour_centroids(y, Fc, moved);
        Progress::Span span(progress, 85 + 5 * round, 90 + 5 * round, "repairing folded faces");
        std::vector<char> free = moved;  // the moved vertices and kFreeRings rings around them
        for (int r = 0; r < kFreeRings; ++r) grow_by_one_ring(Fc, free);
        LocalProblem lp = local_problem(y, Vc.data(), Fc, Nt, s, free);
        FoldingFreeEnergy local(lp.F, lp.N, lp.s, lp.anchor.data(), static_cast<Eigen::Index>(lp.vertex.size()),
                                opt.eta, nt);
        Eigen::VectorXd z = Eigen::Map<const Eigen::VectorXd>(lp.X.data(), 3 * lp.free_count);
        res.iterations += minimize(local, z, &lp.X);
        for (Eigen::Index i = 0; i < lp.free_count; ++i)
          for (int c = 0; c < 3; ++c) y[3 * lp.vertex[i] + c] = z[3 * i + c];
        const int f2 = folded_faces(y, Fc, Nt, nullptr);
        if (f2 >= folds) continue;
        x = std::move(y);
        folds = f2;
      }
    }
    res.energy.push_back(ff_energy(x.data(), Fc, Nt, s, Vc.data(), nu, opt.eta, nullptr));
    const Eigen::Map<const MatrixXdR> Xc(x.data(), nu, 3);
    for (Eigen::Index i = 0; i < nu; ++i) X.row(used[i]) = Xc.row(i);
  } else {
    Eigen::VectorXd ring(V.rows());
    ring.setZero();
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k) ring[F(f, k)] += s[f];
    // Each corner's step factor s_f n_f . (bc_f - x_i) from the old vertices, then each vertex
    // gathers its corners' steps (the serial scatter's sums, bit for bit) and moves.
    const int nt = thread_count(opt.threads);
    const VertexCorners corners(F, V.rows());
    std::vector<double> step(3 * static_cast<size_t>(F.rows()));
    res.energy.push_back(orthogonality_energy(X, F, Nt, s, nt));
    for (int it = 0; it < opt.iterations; ++it) {
      if (progress) progress->report(static_cast<int>(100.0 * it / std::max(1, opt.iterations)), "orthogonality vertex update");
      for_chunks(nt, F.rows(), [&](Eigen::Index b, Eigen::Index e) {
        for (Eigen::Index f = b; f < e; ++f) {
          const Eigen::RowVector3d bc = (X.row(F(f, 0)) + X.row(F(f, 1)) + X.row(F(f, 2))) / 3.0;
          for (int k = 0; k < 3; ++k) step[3 * f + k] = s[f] * Nt.row(f).dot(bc - X.row(F(f, k)));
        }
      });
      for_chunks(nt, V.rows(), [&](Eigen::Index b, Eigen::Index e) {
        for (Eigen::Index i = b; i < e; ++i) {
          if (!(ring[i] > 0)) continue;
          Eigen::RowVector3d d = Eigen::RowVector3d::Zero();
          for (int q = corners.start[i]; q < corners.start[i + 1]; ++q) d += step[corners.corner[q]] * Nt.row(corners.corner[q] / 3);
          X.row(i) += d / ring[i];
        }
      });
      res.energy.push_back(orthogonality_energy(X, F, Nt, s, nt));
      res.iterations = it + 1;
    }
  }
  res.V = (X * h).rowwise() + c;
  res.foldovers = count_foldovers(res.V, F, Nt);
  return res;
}

}  // namespace mf
