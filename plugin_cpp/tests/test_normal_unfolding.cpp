// Unfolding of target normals (normal_unfolding.h): flipped faces and groups are turned back,
// features are not, the result does not depend on the thread count, and the vertex update with
// unfolding no longer follows flipped targets.
#include <gtest/gtest.h>

#include <random>

#include "mesh_fixtures.h"
#include "normal_unfolding.h"
#include "vertex_update.h"

using namespace mf;

namespace {
int unfold(Field3& N, const mf_test::TestMesh& m, int threads = 1) {
  return unfold_normals(N, m.F, VertexCorners(m.F, m.V.rows()), face_areas(m.V, m.F), kUnfoldRounds, threads);
}
}  // namespace

TEST(NormalUnfolding, TurnsBackAFlippedFaceAndAFlippedFan) {
  const auto m = mf_test::grid(12, 12, [](double, double) { return 0.0; }, 0.2);
  Field3 N = face_normals(m.V, m.F);
  std::vector<int> flipped = {40};  // one face, and all the faces around an interior vertex
  const int v = 6 * 13 + 7;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    if (m.F(f, 0) == v || m.F(f, 1) == v || m.F(f, 2) == v) flipped.push_back(static_cast<int>(f));
  ASSERT_GE(flipped.size(), 7u);  // valence 6 here (the grid alternates its diagonals)
  for (int f : flipped) N.row(f) *= -1;
  EXPECT_EQ(unfold(N, m), static_cast<int>(flipped.size()));
  EXPECT_LT((N - face_normals(m.V, m.F)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(NormalUnfolding, KeepsSharpEdgesCornersAndCurvedSurfaces) {
  for (const auto& m : {mf_test::cube(1), mf_test::cube(2), mf_test::cube(5), mf_test::torus(12, 6),
                        mf_test::irregular_sphere(2)}) {
    const Field3 N0 = face_normals(m.V, m.F);
    Field3 N = N0;
    EXPECT_EQ(unfold(N, m), 0) << m.name;
    EXPECT_TRUE(N == N0) << m.name;
  }
}

TEST(NormalUnfolding, SameBitsForAnyThreadCount) {
  const auto m = mf_test::irregular_sphere(4, 0.1);
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0, 0.3);
  std::uniform_real_distribution<double> u(0, 1);
  Field3 N = face_normals(m.V, m.F);
  for (Eigen::Index f = 0; f < N.rows(); ++f) {
    N.row(f) += Eigen::RowVector3d(g(rng), g(rng), g(rng));
    if (u(rng) < 0.05) N.row(f) *= -1;
    N.row(f).normalize();
  }
  Field3 one = N, two = N;
  const int n1 = unfold(one, m, 1), n2 = unfold(two, m, 2);
  EXPECT_GT(n1, 0);
  EXPECT_EQ(n1, n2);
  EXPECT_TRUE(one == two);
}

TEST(NormalUnfolding, VertexUpdateNoLongerFollowsFlippedTargets) {
  // Clean sphere normals with a few targets turned over: the paper's update (no unfolding) folds
  // those faces as asked; with unfolding the result has none against the clean normals.
  const auto m = mf_test::irregular_sphere(3, 0.05);
  const Field3 clean = face_normals(m.V, m.F);
  Field3 N = clean;
  for (Eigen::Index f = 0; f < N.rows(); f += 37) N.row(f) *= -1;
  VertexUpdateOptions paper;
  paper.unfold = false;
  const VertexUpdateResult as_asked = update_vertices(m.V, m.F, N, paper);
  VertexUpdateOptions unfolding;
  unfolding.unfold = true;
  const VertexUpdateResult unfolded = update_vertices(m.V, m.F, N, unfolding);
  EXPECT_GT(count_foldovers(as_asked.V, m.F, clean), 0);
  EXPECT_EQ(count_foldovers(unfolded.V, m.F, clean), 0);
  EXPECT_EQ(unfolded.unfolded, static_cast<int>((N.rows() + 36) / 37));
  EXPECT_EQ(unfolded.foldovers, 0);
}
