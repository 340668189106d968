// Metrics (MSAE, E_v,2, D_global, D_local), exact point-to-triangle distance and the noise model.
#include <gtest/gtest.h>

#include <random>

#include "mesh_fixtures.h"
#include "mesh_metrics.h"
#include "mesh_noise.h"
#include "point_mesh_distance.h"
#include "threads.h"

using namespace mf;

TEST(MeshMetrics, MeshAgainstItself) {
  for (const auto& m : mf_test::all_meshes()) {
    EXPECT_EQ(msae(m.V, m.V, m.F), 0.0) << m.name;
    EXPECT_LT(ev2(m.V, m.F, m.V, m.F), 1e-12) << m.name;
    const DenoisingError e = denoising_error(m.V, m.F, m.V, m.F);
    EXPECT_EQ(e.foldovers, 0);
    EXPECT_EQ(e.msae, 0.0);
  }
}

TEST(MeshMetrics, DisplacedPlane) {
  const auto ref = mf_test::grid(8, 6, [](double, double) { return 0.0; }, 0.3);
  MatrixXdR V = ref.V;
  V.col(2).array() += 0.25;  // every vertex 0.25 above the plane, inside its footprint
  EXPECT_NEAR(ev2(V, ref.F, ref.V, ref.F), 0.25, 1e-12);
  EXPECT_NEAR(msae(V, ref.V, ref.F), 0.0, 1e-24);
  // One face tilted: the MSAE is that face's squared angle over #F.
  const auto g = mf_test::grid(1, 1, [](double, double) { return 0.0; });
  MatrixXdR W = g.V;
  W(3, 2) = 1.0;  // lifts the vertex used by one or both faces
  const Field3 a = face_normals(W, g.F), b = face_normals(g.V, g.F);
  double expect = 0;
  for (int f = 0; f < 2; ++f) {
    const double ang = std::acos(std::clamp(a.row(f).dot(b.row(f)), -1.0, 1.0));
    expect += ang * ang / 2;
  }
  EXPECT_NEAR(msae(W, g.V, g.F), expect, 1e-12);
}

TEST(MeshMetrics, FlippedFacesAreFoldovers) {
  const auto m = mf_test::torus(8, 6);
  MatrixXdR V = m.V;
  V.col(2) *= -1;  // mirror: every normal's z flips; faces near the equator turn more than 90 deg
  const DenoisingError e = denoising_error(V, m.F, m.V, m.F);
  EXPECT_GT(e.foldovers, 0);
  EXPECT_GT(e.msae, 0.1);
}

TEST(MeshMetrics, TriangleQuality) {
  MatrixXdR V(4, 3);
  V << 0, 0, 0, 1, 0, 0, 0.5, std::sqrt(3.0) / 2, 0, 0.5, -std::sqrt(3.0) / 2, 0;
  MatrixX3iR F(2, 3);
  F << 0, 1, 2, 1, 0, 3;
  EXPECT_NEAR(d_global(V, F), 1.0, 1e-12);
  EXPECT_NEAR(d_local(V, F), 1.0, 1e-12);
  V(3, 1) = -0.5 * std::sqrt(3.0) / 2;  // half the height: half the area
  EXPECT_NEAR(d_global(V, F), 0.5, 1e-12);
}

TEST(PointMeshDistance, TreeMatchesBruteForce) {
  const auto m = mf_test::irregular_sphere(3);
  const TriangleTree tree(m.V, m.F);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1.6, 1.6);
  for (int q = 0; q < 300; ++q) {
    const Eigen::Vector3d p(U(rng), U(rng), U(rng));
    double brute = std::numeric_limits<double>::infinity();
    for (Eigen::Index f = 0; f < m.F.rows(); ++f)
      brute = std::min(brute, (closest_point_on_triangle(p, m.V.row(m.F(f, 0)).transpose(), m.V.row(m.F(f, 1)).transpose(),
                                                         m.V.row(m.F(f, 2)).transpose()) - p).squaredNorm());
    EXPECT_NEAR(tree.squared_distance(p), brute, 1e-14);
  }
}

// The hint (the previous query's nearest triangle) and the Z-order of the batch only prune:
// every value is the same double as an unhinted query's (and brute force's to rounding), for
// any hint and thread count; a non-finite query point does not disturb the others.
TEST(PointMeshDistance, HintsAndOrderDoNotChangeValues) {
  const auto m = mf_test::irregular_sphere(4);
  const TriangleTree tree(m.V, m.F);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1.6, 1.6);
  MatrixXdR P(400, 3);
  for (Eigen::Index i = 0; i < P.rows(); ++i) P.row(i) << U(rng), U(rng), U(rng);
  int hint = -1;
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    const Eigen::Vector3d p = P.row(i).transpose();
    double brute = std::numeric_limits<double>::infinity();
    for (Eigen::Index f = 0; f < m.F.rows(); ++f)
      brute = std::min(brute, (closest_point_on_triangle(p, m.V.row(m.F(f, 0)).transpose(), m.V.row(m.F(f, 1)).transpose(),
                                                         m.V.row(m.F(f, 2)).transpose()) - p).squaredNorm());
    const double plain = tree.squared_distance(p);
    int far_hint = static_cast<int>((i * 7919) % m.F.rows());
    EXPECT_EQ(tree.squared_distance(p, hint), plain);
    EXPECT_EQ(tree.squared_distance(p, far_hint), plain);
    EXPECT_NEAR(plain, brute, 1e-14);
  }
  Eigen::VectorXd one, two;
  {
    const ThreadScope s(1);
    one = squared_distances_to_mesh(P, m.V, m.F);
  }
  {
    const ThreadScope s(2);
    two = squared_distances_to_mesh(P, m.V, m.F);
  }
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    EXPECT_EQ(one[i], tree.squared_distance(P.row(i).transpose()));
    EXPECT_EQ(two[i], one[i]);
  }
  P(3, 1) = std::numeric_limits<double>::quiet_NaN();
  const Eigen::VectorXd with_nan = squared_distances_to_mesh(P, m.V, m.F);
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    if (i != 3) EXPECT_EQ(with_nan[i], one[i]);
}

// Both directions in one call: the same doubles as two one-way calls on the samples (vertices,
// then centroids), for one and two threads; a bad face index is an exception, not a crash
// inside the parallel block.
TEST(PointMeshDistance, BothWaysEqualsTwoOneWayCalls) {
  const auto a = mf_test::irregular_sphere(3);
  auto b = mf_test::irregular_sphere(4);
  b.V *= 1.1;
  const MatrixXdR SA = vertices_and_centroids(a.V, a.F), SB = vertices_and_centroids(b.V, b.F);
  ASSERT_EQ(SA.rows(), a.V.rows() + a.F.rows());
  for (int k = 0; k < 3; ++k)
    EXPECT_EQ(SA(a.V.rows() + 5, k), (a.V(a.F(5, 0), k) + a.V(a.F(5, 1), k) + a.V(a.F(5, 2), k)) / 3);
  const Eigen::VectorXd ab = squared_distances_to_mesh(SA, b.V, b.F), ba = squared_distances_to_mesh(SB, a.V, a.F);
  for (int threads : {1, 2}) {
    const ThreadScope s(threads);
    const auto [da, db] = squared_distances_both_ways(a.V, a.F, b.V, b.F);
    ASSERT_EQ(da.size(), ab.size());
    ASSERT_EQ(db.size(), ba.size());
    EXPECT_TRUE((da.array() == ab.array()).all()) << threads;
    EXPECT_TRUE((db.array() == ba.array()).all()) << threads;
  }
  MatrixX3iR bad = b.F;
  bad(7, 2) = static_cast<int>(b.V.rows());
  EXPECT_THROW(squared_distances_both_ways(a.V, a.F, b.V, bad), std::invalid_argument);
  EXPECT_THROW(squared_distances_both_ways(a.V, MatrixX3iR(0, 3), b.V, b.F), std::invalid_argument);
}

// The diff's normal angles: a face turned by a known angle reads it, a zero-area face on either
// side is left out (so the result is shorter than F).
TEST(MeshMetrics, FaceNormalAnglesLeaveOutDegenerateFaces) {
  MatrixXdR V(5, 3), W(5, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 2, 0, 0;
  W = V;
  const double a = 0.3;
  W(3, 2) = std::tan(a);  // vertex 3 lifted: face (1, 3, 2) tilts about the edge (1, 2)
  MatrixX3iR F(3, 3);
  F << 0, 1, 2, 1, 3, 2, 0, 1, 4;  // the last face is a segment (zero area) in both
  const Eigen::VectorXd ang = face_normal_angles_deg(V, W, F);
  ASSERT_EQ(ang.size(), 2);
  EXPECT_EQ(ang[0], 0.0);
  // Face (1, 3, 2) tilts about its edge (1, 2), at distance 1/sqrt(2) from vertex 3.
  EXPECT_NEAR(ang[1], std::atan(std::tan(a) * std::sqrt(2.0)) * 180.0 / M_PI, 1e-12);
  EXPECT_THROW(face_normal_angles_deg(V.topRows(4), W, F), std::invalid_argument);
}

// The diff's topology counts on meshes whose answers are known by hand.
TEST(TopologyCounts, KnownMeshes) {
  MatrixX3iR tetra(4, 3);
  tetra << 0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2;
  TopologyCounts t = topology_counts(tetra, 5);  // vertex 4 unused: no component of its own
  EXPECT_EQ(t.components, 1);
  EXPECT_EQ(t.boundary_loops, 0);
  EXPECT_EQ(t.non_manifold_edges, 0);
  EXPECT_TRUE(t.closed);
  // A quad (two triangles), a lone triangle, three triangles on edge (7, 8), and a face
  // repeating a vertex (its edge (12, 12) is a boundary edge of a loop of its own).
  MatrixX3iR F(7, 3);
  F << 0, 1, 2, 0, 2, 3, 4, 5, 6, 7, 8, 9, 8, 7, 10, 7, 8, 11, 12, 12, 13;
  t = topology_counts(F, 14);
  EXPECT_EQ(t.components, 4);
  EXPECT_EQ(t.boundary_loops, 4);
  EXPECT_EQ(t.non_manifold_edges, 1);
  EXPECT_FALSE(t.closed);
  F(0, 1) = 14;
  EXPECT_THROW(topology_counts(F, 14), std::invalid_argument);
}

TEST(PointMeshDistance, ClosestPointRegions) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_TRUE(closest_point_on_triangle({0.2, 0.2, 3}, a, b, c).isApprox(Eigen::Vector3d(0.2, 0.2, 0)));
  EXPECT_TRUE(closest_point_on_triangle({-1, -1, 0}, a, b, c).isApprox(a));
  EXPECT_TRUE(closest_point_on_triangle({2, -0.5, 1}, a, b, c).isApprox(b));
  EXPECT_TRUE(closest_point_on_triangle({0.5, -2, 0}, a, b, c).isApprox(Eigen::Vector3d(0.5, 0, 0)));
  EXPECT_TRUE(closest_point_on_triangle({1, 1, 0}, a, b, c).isApprox(Eigen::Vector3d(0.5, 0.5, 0)));
}

TEST(MeshNoise, SeededAndScaled) {
  const auto m = mf_test::torus(60, 40);
  const double h = mean_edge_length(m.V, m.F);
  const MatrixXdR a = add_gaussian_noise(m.V, m.F, {0.3, 42}), b = add_gaussian_noise(m.V, m.F, {0.3, 42});
  const MatrixXdR c = add_gaussian_noise(m.V, m.F, {0.3, 43});
  EXPECT_TRUE((a.array() == b.array()).all());
  EXPECT_FALSE((a.array() == c.array()).all());
  const Eigen::VectorXd d2 = (a - m.V).rowwise().squaredNorm();
  EXPECT_NEAR(d2.mean() / (0.3 * 0.3 * h * h), 1.0, 0.06);  // E[g^2] = sigma^2
  // Directions are isotropic: each axis carries about a third of the displacement energy.
  const Eigen::RowVector3d per_axis = (a - m.V).array().square().colwise().sum() / (a - m.V).squaredNorm();
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(per_axis[k], 1.0 / 3, 0.03);
  EXPECT_THROW(add_gaussian_noise(m.V, m.F, {-1, 0}), std::invalid_argument);
  EXPECT_TRUE((add_gaussian_noise(m.V, m.F, {0.0, 1}).array() == m.V.array()).all());
}
