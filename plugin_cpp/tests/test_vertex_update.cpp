// Vertex updates (30)/(31) and (29): exact gradient, no foldovers, isolated vertices, energies.
#include <gtest/gtest.h>

#include "mesh_fixtures.h"
#include "mesh_metrics.h"
#include "mesh_noise.h"
#include "vertex_update.h"

using namespace mf;

TEST(VertexUpdate, GradientMatchesFiniteDifferences) {
  const auto m = mf_test::irregular_sphere(1);
  const MatrixXdR X = add_gaussian_noise(m.V, m.F, {0.2, 4});
  const Field3 N = face_normals(m.V, m.F);
  const Eigen::VectorXd s = face_areas(m.V, m.F);
  const double eta = 0.3;
  MatrixXdR G;
  folding_free_energy(X, m.F, N, s, m.V, eta, &G);
  const double h = 1e-6;
  double worst = 0;
  for (Eigen::Index i = 0; i < X.rows(); ++i)
    for (int c = 0; c < 3; ++c) {
      MatrixXdR Xp = X, Xm = X;
      Xp(i, c) += h;
      Xm(i, c) -= h;
      const double fd = (folding_free_energy(Xp, m.F, N, s, m.V, eta) - folding_free_energy(Xm, m.F, N, s, m.V, eta)) / (2 * h);
      worst = std::max(worst, std::abs(fd - G(i, c)) / std::max(1.0, std::abs(fd)));
    }
  EXPECT_LT(worst, 1e-6);
}

TEST(VertexUpdate, FoldingFreeHasNoFoldoversOnNoisyCase) {
  // Sphere at sigma = 0.4 mean edge in random directions, the clean normals as targets (Fig. 3).
  const auto clean = mf_test::irregular_sphere(4, 0.05);
  int orth_foldovers = 0;
  for (uint64_t seed : {1, 2, 3}) {
    const MatrixXdR noisy = add_gaussian_noise(clean.V, clean.F, {0.4, seed});
    const Field3 N = face_normals(clean.V, clean.F);
    const VertexUpdateResult ff = update_vertices(noisy, clean.F, N);
    EXPECT_EQ(ff.foldovers, 0) << "seed " << seed;
    EXPECT_EQ(count_foldovers(ff.V, clean.F, N), 0);
    EXPECT_LT(ff.energy.back(), ff.energy.front());
    EXPECT_LT(msae(ff.V, clean.V, clean.F), 0.1 * msae(noisy, clean.V, clean.F));
    VertexUpdateOptions o;
    o.method = VertexUpdateMethod::Orthogonality;
    const VertexUpdateResult orth = update_vertices(noisy, clean.F, N, o);
    EXPECT_LE(orth.energy.back(), orth.energy.front());
    EXPECT_EQ(orth.foldovers, count_foldovers(orth.V, clean.F, N));
    orth_foldovers += orth.foldovers;
  }
  // What the folding-free update is for (Figure 3): at this noise the classic update folds faces.
  EXPECT_GT(orth_foldovers, 0);
}

TEST(VertexUpdate, CleanNormalsKeepTheCleanMesh) {
  const auto m = mf_test::torus(20, 10);
  const Field3 N = face_normals(m.V, m.F);
  for (auto method : {VertexUpdateMethod::FoldingFree, VertexUpdateMethod::Orthogonality}) {
    VertexUpdateOptions o;
    o.method = method;
    const VertexUpdateResult r = update_vertices(m.V, m.F, N, o);
    EXPECT_LT((r.V - m.V).cwiseAbs().maxCoeff(), 1e-5) << int(method);
    EXPECT_EQ(r.foldovers, 0);
  }
}

TEST(VertexUpdate, IsolatedVertexStays) {
  const auto m = mf_test::torus(10, 8);
  MatrixXdR V(m.V.rows() + 1, 3);
  V << add_gaussian_noise(m.V, m.F, {0.2, 9}), Eigen::RowVector3d(9, 9, 9);
  const Field3 N = face_normals(m.V, m.F);
  for (auto method : {VertexUpdateMethod::FoldingFree, VertexUpdateMethod::Orthogonality}) {
    VertexUpdateOptions o;
    o.method = method;
    const VertexUpdateResult r = update_vertices(V, m.F, N, o);
    EXPECT_LT((r.V.row(V.rows() - 1) - V.row(V.rows() - 1)).norm(), 1e-9);
  }
}

TEST(VertexUpdate, BadInput) {
  const auto m = mf_test::torus(8, 6);
  const Field3 N = face_normals(m.V, m.F);
  EXPECT_THROW(update_vertices(m.V, m.F, Field3(N.topRows(3))), std::invalid_argument);
  Field3 Nn = N;
  Nn(0, 0) = std::nan("");
  EXPECT_THROW(update_vertices(m.V, m.F, Nn), std::invalid_argument);
  VertexUpdateOptions o;
  o.eta = 0;
  EXPECT_THROW(update_vertices(m.V, m.F, N, o), std::invalid_argument);
  o = {};
  o.iterations = -1;
  EXPECT_THROW(update_vertices(m.V, m.F, N, o), std::invalid_argument);
}

TEST(VertexUpdate, CheckedFacesSkipOnlyTheConnectivityCheck) {
  // The denoisers pass faces_checked: the same result, bit for bit; without it, a face that
  // repeats a vertex is still refused.
  const auto clean = mf_test::irregular_sphere(3, 0.05);
  const MatrixXdR noisy = add_gaussian_noise(clean.V, clean.F, {0.3, 7});
  const Field3 N = face_normals(clean.V, clean.F);
  const VertexUpdateResult checked = update_vertices(noisy, clean.F, N);
  const VertexUpdateResult skipped = update_vertices(noisy, clean.F, N, {}, nullptr, /*faces_checked=*/true);
  EXPECT_EQ(checked.iterations, skipped.iterations);
  EXPECT_TRUE(checked.V.cwiseEqual(skipped.V).all());
  MatrixX3iR bad = clean.F;
  bad(0, 1) = bad(0, 0);
  EXPECT_THROW(update_vertices(noisy, bad, N), std::invalid_argument);
}
