// Degenerate faces (zero area, a repeated vertex), duplicate and unreferenced vertices inside the
// denoisers (working_mesh.h): the output has the input's vertices and faces, in order, and the
// degenerate faces do not steer it: away from them the result is the clean mesh's, bit for bit.
#include <gtest/gtest.h>

#include "mesh_denoise.h"
#include "mesh_fixtures.h"
#include "mesh_noise.h"
#include "working_mesh.h"

using namespace mf;

namespace {

struct Dirty {
  MatrixXdR V;
  MatrixX3iR F;
  int copy;                   // the duplicate of vertex b
  int b;
  std::vector<int> clean_of;  // face of the dirty mesh -> face of the clean one, -1 if degenerate
};

// As the Stanford dragon has it: vertex b of one face's edge (a, b) duplicated, the face across
// that edge re-pointed to the copy, and a zero-area sliver (b, a, b') closing the crack (put
// second); then a face repeating a vertex and an unreferenced vertex at the end.
Dirty make_dirty(const MatrixXdR& V, const MatrixX3iR& F) {
  const int a = F(0, 0), b = F(0, 1), n = static_cast<int>(V.rows());
  int g = -1;
  for (int f = 1; f < F.rows() && g < 0; ++f)
    for (int k = 0; k < 3; ++k)
      if (F(f, k) == b && F(f, (k + 1) % 3) == a) g = f;
  EXPECT_GE(g, 0);
  Dirty d;
  d.V.resize(n + 2, 3);
  d.V << V, V.row(b), Eigen::RowVector3d(50, -20, 7);
  d.copy = n, d.b = b;
  d.F.resize(F.rows() + 2, 3);
  for (int f = 0, out = 0; f < F.rows(); ++f) {
    if (f == 1) d.F.row(out++) << b, a, n, d.clean_of.push_back(-1);
    d.F.row(out) = F.row(f);
    for (int k = 0; k < 3; ++k)
      if (f == g && d.F(out, k) == b) d.F(out, k) = n;
    d.clean_of.push_back(f);
    ++out;
  }
  d.F.row(F.rows() + 1) << F(3, 2), F(3, 2), F(3, 0);
  d.clean_of.push_back(-1);
  return d;
}

void expect_clean_result(const Dirty& d, const DenoiseResult& dirty, const DenoiseResult& clean, const char* what) {
  const Eigen::Index n = clean.V.rows();
  ASSERT_EQ(dirty.V.rows(), d.V.rows()) << what;
  ASSERT_EQ(dirty.filter.normals.rows(), d.F.rows()) << what;
  EXPECT_TRUE(dirty.V.topRows(n) == clean.V) << what << ": the degenerate faces steered the result";
  EXPECT_TRUE(dirty.V.row(d.copy) == dirty.V.row(d.b)) << what << ": the duplicate opened a crack";
  EXPECT_TRUE(dirty.V.row(n + 1) == d.V.row(n + 1)) << what << ": the unreferenced vertex moved";
  for (size_t f = 0; f < d.clean_of.size(); ++f) {
    if (d.clean_of[f] >= 0)
      EXPECT_TRUE(dirty.filter.normals.row(f) == clean.filter.normals.row(d.clean_of[f])) << what << " face " << f;
    else
      EXPECT_NEAR(dirty.filter.normals.row(f).norm(), 1.0, 1e-12) << what << " face " << f;
  }
  EXPECT_EQ(dirty.update.foldovers, clean.update.foldovers) << what;
}

}  // namespace

TEST(WorkingMesh, CleanMeshIsUsedAsIs) {
  const auto m = mf_test::torus(12, 8);
  const WorkingMesh w = working_mesh(m.V, m.F, "test");
  EXPECT_TRUE(w.identity);
  EXPECT_EQ(w.welded, 0);
  EXPECT_EQ(w.dropped, 0);
}

TEST(WorkingMesh, EveryDenoiserIgnoresDegenerateFacesAndKeepsTheInputsElements) {
  const auto m = mf_test::torus(16, 10);
  const MatrixXdR noisy = add_gaussian_noise(m.V, m.F, {0.3, 5});
  const Dirty d = make_dirty(noisy, m.F);
  const WorkingMesh w = working_mesh(d.V, d.F, "test");
  EXPECT_FALSE(w.identity);
  EXPECT_EQ(w.welded, 1);
  EXPECT_EQ(w.dropped, 2);
  EXPECT_TRUE(w.F == m.F);
  EXPECT_THROW(mesh_topology(d.V, d.F, "test"), std::invalid_argument);  // refused before
  expect_clean_result(d, denoise_high_order(d.V, d.F), denoise_high_order(noisy, m.F), "w-HO");
  expect_clean_result(d, denoise_laplacian(d.V, d.F), denoise_laplacian(noisy, m.F), "l1-Laplacian");
  expect_clean_result(d, denoise_tv(d.V, d.F), denoise_tv(noisy, m.F), "TV");
  expect_clean_result(d, denoise_bilateral(d.V, d.F), denoise_bilateral(noisy, m.F), "bilateral");
  expect_clean_result(d, denoise_l0(d.V, d.F), denoise_l0(noisy, m.F), "l0");
  const VertexUpdateOptions ff;
  expect_clean_result(d, denoise_l0(d.V, d.F, {}, &ff), denoise_l0(noisy, m.F, {}, &ff), "l0 + folding-free");
  // The normals-only filter.
  const NormalFilterResult a = high_order_normal_filtering(d.V, d.F), b = high_order_normal_filtering(noisy, m.F);
  ASSERT_EQ(a.normals.rows(), d.F.rows());
  for (size_t f = 0; f < d.clean_of.size(); ++f)
    if (d.clean_of[f] >= 0) EXPECT_TRUE(a.normals.row(f) == b.normals.row(d.clean_of[f])) << f;
}

TEST(WorkingMesh, WeldingThatWouldJoinTouchingSheetsIsUndone) {
  // Two tori on top of each other: every vertex of the second duplicates one of the first, so
  // welding would give every edge four faces. The degenerate face is still left out.
  const auto m = mf_test::torus(10, 6);
  const Eigen::Index n = m.V.rows();
  MatrixXdR V(2 * n, 3);
  V << m.V, m.V;
  MatrixX3iR F(2 * m.F.rows() + 1, 3);
  F << m.F, (m.F.array() + static_cast<int>(n)).matrix(), 0, 0, 1;
  const WorkingMesh w = working_mesh(V, F, "test");
  EXPECT_EQ(w.welded, 0);
  EXPECT_EQ(w.dropped, 1);
  const DenoiseResult r = denoise_high_order(V, F);
  EXPECT_EQ(r.V.rows(), V.rows());
  EXPECT_TRUE(r.V.allFinite());
}

TEST(WorkingMesh, NothingLeftIsRefused) {
  MatrixXdR V(3, 3);
  V << 0, 0, 0, 1, 0, 0, 2, 0, 0;  // collinear
  MatrixX3iR F(1, 3);
  F << 0, 1, 2;
  try {
    denoise_high_order(V, F);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("every face is degenerate"), std::string::npos) << e.what();
  }
}

TEST(WorkingMesh, WhatIsWrongWithTheKeptFacesIsSaidInTheInputsNumbers) {
  // Three faces on the edge (0, 3), the middle one of zero area (vertex 1 lies on the edge): once
  // it is left out, faces 0 and 2 run along the edge the same way. Found by the fuzz test, which
  // got "faces 0 and 1" (the working mesh's numbers) and no word of the degenerate face.
  MatrixXdR V(5, 3);
  V << 0, 0, 0, 0.5, 0.5, 0, 1, 0, 0, 1, 1, 0, 0.9, -0.1, 1.1;
  MatrixX3iR F(3, 3);
  F << 0, 2, 3, 0, 3, 1, 3, 0, 4;
  try {
    denoise_high_order(V, F);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("faces 0 and 2 run along their shared edge (0, 3)"), std::string::npos) << m;
    EXPECT_NE(m.find("1 degenerate face(s)"), std::string::npos) << m;
  }
}
