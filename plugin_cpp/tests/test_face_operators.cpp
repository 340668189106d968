// Invariants of the face-field operators of Section 3, over closed, with-boundary, irregular and
// multi-component meshes generated in code.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>

#include "face_operators.h"
#include "mesh_fixtures.h"

using namespace mf;
using mf_test::all_meshes;

namespace {

Eigen::MatrixXd random_field(Eigen::Index rows, int cols, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0, 1);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = N(rng);
  return m;
}

double rel(double a, double b) { return std::abs(a - b) / std::max({std::abs(a), std::abs(b), 1e-300}); }

}  // namespace

TEST(FaceOperators, GradientDivergenceAdjoint) {
  for (const auto& m : all_meshes()) {
    const FaceOperators op = face_operators(m.V, m.F);
    for (unsigned s = 0; s < 3; ++s) {
      const Eigen::MatrixXd u = random_field(op.num_faces(), 3, 10 + s), q = random_field(op.num_edges(), 3, 20 + s);
      const Eigen::MatrixXd gu = op.grad * u, divq = op.div * q;
      const double lhs = inner_edges(op, gu, q), rhs = inner_faces(op, u, -divq);
      EXPECT_LT(rel(lhs, rhs), 1e-10) << m.name << " <grad u, q> = " << lhs << ", <u, -div q> = " << rhs;
    }
  }
}

TEST(FaceOperators, SecondOrderAdjointFromFormula13) {
  for (const auto& m : all_meshes()) {
    const FaceOperators op = face_operators(m.V, m.F);
    for (unsigned s = 0; s < 3; ++s) {
      const Eigen::MatrixXd u = random_field(op.num_faces(), 3, 30 + s), p = random_field(op.num_lines(), 3, 40 + s);
      const Eigen::MatrixXd g2u = op.grad2 * u, adj = op.grad2_adjoint * p;
      const double lhs = inner_lines(op, g2u, p), rhs = inner_faces(op, u, adj);
      EXPECT_LT(rel(lhs, rhs), 1e-10) << m.name << " <grad2 u, p> = " << lhs << ", <u, grad2* p> = " << rhs;
    }
  }
}

TEST(FaceOperators, SecondOrderOfConstantIsZero) {
  for (const auto& m : all_meshes()) {
    const FaceOperators op = face_operators(m.V, m.F);
    const Eigen::VectorXd one = Eigen::VectorXd::Constant(op.num_faces(), 2.5);
    EXPECT_LT((op.grad2 * one).cwiseAbs().maxCoeff(), 1e-13) << m.name;
    EXPECT_LT((op.grad * one).cwiseAbs().maxCoeff(), 1e-13) << m.name;
    EXPECT_LT((op.laplacian * one).cwiseAbs().maxCoeff(), 1e-12) << m.name;
  }
}

TEST(FaceOperators, LaplacianIsDivergenceOfGradient) {
  for (const auto& m : all_meshes()) {
    const FaceOperators op = face_operators(m.V, m.F);
    const Eigen::MatrixXd u = random_field(op.num_faces(), 2, 7);
    const Eigen::MatrixXd a = op.laplacian * u, b = op.div * (op.grad * u);
    EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-10 * std::max(1.0, a.cwiseAbs().maxCoeff())) << m.name;
    // Self-adjoint in V_M.
    const Eigen::MatrixXd v = random_field(op.num_faces(), 2, 8);
    EXPECT_LT(rel(inner_faces(op, op.laplacian * u, v), inner_faces(op, u, op.laplacian * v)), 1e-10) << m.name;
  }
}

// A double-sided triangle (two faces on the same three edges, opposite orientations): every
// neighbour of a face is the other face, so rows list a column more than once and the entries
// must add up (grad2 row: 1 + 1 on the other face, -2 on its own).
TEST(FaceOperators, RepeatedColumnsAddUp) {
  MatrixXdR V(3, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  MatrixX3iR F(2, 3);
  F << 0, 1, 2, 0, 2, 1;
  const FaceOperators op = face_operators(V, F);
  for (int l = 0; l < op.num_lines(); ++l) {
    EXPECT_EQ(op.grad2.row(l).nonZeros(), 2) << l;
    EXPECT_EQ(op.grad2.coeff(l, 1 - l / 3), 2.0) << l;
    EXPECT_EQ(op.grad2.coeff(l, l / 3), -2.0) << l;
  }
  const Eigen::VectorXd u = (Eigen::VectorXd(2) << 1.0, -3.0).finished();
  EXPECT_LT(((op.laplacian - SparseMatrixR(op.div * op.grad)) * u).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::MatrixXd p = random_field(op.num_lines(), 1, 3);
  EXPECT_LT(rel(inner_lines(op, op.grad2 * u, p), inner_faces(op, u, op.grad2_adjoint * p)), 1e-12);
}

TEST(FaceOperators, JumpAndSecondDifferenceValues) {
  const auto m = mf_test::torus(6, 5);
  const FaceOperators op = face_operators(m.V, m.F);
  const Eigen::MatrixXd u = random_field(op.num_faces(), 1, 3);
  const Eigen::VectorXd gu = op.grad * u, g2u = op.grad2 * u;
  for (int e = 0; e < op.num_edges(); ++e) {
    // (5): +-(u_f0 - u_f1) for consistently oriented faces, orientation-independent magnitude.
    const int f0 = op.topo.edge_faces(e, 0), f1 = op.topo.edge_faces(e, 1);
    EXPECT_NEAR(std::abs(gu[e]), std::abs(u(f0) - u(f1)), 1e-14);
  }
  for (int f = 0; f < op.num_faces(); ++f)
    for (int j = 0; j < 3; ++j) {
      const int a = op.topo.face_neighbors(f, (j + 1) % 3), b = op.topo.face_neighbors(f, (j + 2) % 3);
      EXPECT_NEAR(g2u[3 * f + j], u(a) + u(b) - 2 * u(f), 1e-14);  // (9)
    }
}

TEST(FaceOperators, NeumannBoundaryRule) {
  const auto m = mf_test::grid(4, 3, [](double, double) { return 0.0; });
  const FaceOperators op = face_operators(m.V, m.F);
  int inactive = 0;
  for (int l = 0; l < op.num_lines(); ++l) {
    const int f = l / 3, j = l % 3;
    const bool interior = op.topo.face_neighbors(f, (j + 1) % 3) >= 0 && op.topo.face_neighbors(f, (j + 2) % 3) >= 0;
    EXPECT_EQ(bool(op.line_active[l]), interior);
    if (!interior) {
      ++inactive;
      EXPECT_EQ(op.grad2.row(l).nonZeros(), 0);  // (10): 0 when e+ or e- is on the boundary
    }
  }
  EXPECT_GT(inactive, 0);
  for (int e = 0; e < op.num_edges(); ++e)
    if (op.topo.is_boundary_edge(e)) {
      EXPECT_EQ(op.grad.row(e).nonZeros(), 0);  // (5): no jump across the boundary
    }
}

TEST(FaceOperators, GeometryOfLines) {
  // Equilateral triangle of side 1: barycenter-to-vertex lines have length 1/sqrt(3).
  MatrixXdR V(3, 3);
  V << 0, 0, 0, 1, 0, 0, 0.5, std::sqrt(3.0) / 2, 0;
  MatrixX3iR F(1, 3);
  F << 0, 1, 2;
  const FaceOperators op = face_operators(V, F);
  EXPECT_NEAR(op.area[0], std::sqrt(3.0) / 4, 1e-15);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(op.line_length[j], 1 / std::sqrt(3.0), 1e-15);
  for (int e = 0; e < 3; ++e) EXPECT_NEAR(op.edge_length[e], 1.0, 1e-15);
  EXPECT_EQ(op.grad2.nonZeros(), 0);
}

TEST(MeshChecks, RejectsBadInput) {
  auto m = mf_test::torus(6, 5);
  auto expect_bad = [](const MatrixXdR& V, const MatrixX3iR& F, const char* what) {
    EXPECT_THROW(face_operators(V, F), std::invalid_argument) << what;
  };
  expect_bad(MatrixXdR(0, 3), m.F, "no vertices");
  expect_bad(m.V, MatrixX3iR(0, 3), "no faces");
  MatrixXdR Vn = m.V;
  Vn(2, 1) = std::nan("");
  expect_bad(Vn, m.F, "NaN");
  MatrixX3iR Fo = m.F;
  Fo(3, 2) = static_cast<int>(m.V.rows());
  expect_bad(m.V, Fo, "index out of range");
  Fo = m.F;
  Fo(3, 2) = -1;
  expect_bad(m.V, Fo, "negative index");
  Fo = m.F;
  Fo(0, 1) = Fo(0, 0);
  expect_bad(m.V, Fo, "repeated vertex");
  // Non-manifold: a third face on edge (F(0,0), F(0,1)).
  MatrixXdR V2(m.V.rows() + 1, 3);
  V2 << m.V, Eigen::RowVector3d(0, 0, 9);
  MatrixX3iR F2(m.F.rows() + 1, 3);
  F2 << m.F, Eigen::RowVector3i(m.F(0, 1), m.F(0, 0), static_cast<int>(m.V.rows()));
  expect_bad(V2, F2, "non-manifold edge");
  // Inconsistent orientation: flip one face.
  Fo = m.F;
  std::swap(Fo(4, 1), Fo(4, 2));
  expect_bad(m.V, Fo, "flipped face");
  // Zero-area face: collapse three vertices of a face onto a line.
  MatrixXdR Vz = m.V;
  Vz.row(m.F(0, 2)) = 0.5 * (Vz.row(m.F(0, 0)) + Vz.row(m.F(0, 1)));
  expect_bad(Vz, m.F, "zero-area face");
}

TEST(MeshChecks, IsolatedVerticesAllowed) {
  auto m = mf_test::torus(6, 5);
  MatrixXdR V(m.V.rows() + 1, 3);
  V << m.V, Eigen::RowVector3d(7, 7, 7);
  EXPECT_NO_THROW(face_operators(V, m.F));
  const FaceOperators op = face_operators(V, m.F);
  EXPECT_EQ(op.topo.vertex_valence.back(), 0);
}

// The edge-key order of mesh_topology, mean_edge_length and the noise estimate is the order
// std::sort gives by (key, position), for ordinary buckets and for a fan's apex (> 32 edges).
TEST(MeshChecks, EdgeKeyOrderIsTheSortedOrder) {
  std::mt19937 rng(7);
  for (int nv : {1, 5, 200, 3000}) {
    std::uniform_int_distribution<uint32_t> vert(0, static_cast<uint32_t>(nv - 1));
    std::vector<uint64_t> keys;
    for (int i = 0; i < 6 * nv; ++i) {
      uint32_t a = vert(rng), b = vert(rng);
      if (i % 3 == 0) a = 0;  // vertex 0 the apex of a fan
      keys.push_back(static_cast<uint64_t>(std::min(a, b)) << 32 | std::max(a, b));
    }
    std::vector<uint32_t> want(keys.size());
    for (size_t i = 0; i < want.size(); ++i) want[i] = static_cast<uint32_t>(i);
    std::sort(want.begin(), want.end(), [&](uint32_t x, uint32_t y) { return keys[x] != keys[y] ? keys[x] < keys[y] : x < y; });
    EXPECT_EQ(order_by_edge_key(keys), want) << nv << " vertices";
  }
  EXPECT_TRUE(order_by_edge_key({}).empty());
}

// A subset of the operators: the asked ones bit for bit those of the full set, the others empty.
TEST(FaceOperators, SubsetBuildsOnlyWhatIsAsked) {
  auto same = [](const SparseMatrixR& a, const SparseMatrixR& b) {
    return a.rows() == b.rows() && a.cols() == b.cols() && a.nonZeros() == b.nonZeros() &&
           std::equal(a.outerIndexPtr(), a.outerIndexPtr() + a.rows() + 1, b.outerIndexPtr()) &&
           std::equal(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros(), b.innerIndexPtr()) &&
           std::equal(a.valuePtr(), a.valuePtr() + a.nonZeros(), b.valuePtr());
  };
  for (const auto& m : all_meshes()) {
    const FaceOperators all = face_operators(m.V, m.F);
    const std::pair<unsigned, const SparseMatrixR FaceOperators::*> ops[] = {
        {kGrad, &FaceOperators::grad},
        {kDiv, &FaceOperators::div},
        {kGrad2, &FaceOperators::grad2},
        {kGrad2Adjoint, &FaceOperators::grad2_adjoint},
        {kLaplacian, &FaceOperators::laplacian}};
    for (unsigned which : {unsigned{kGrad}, unsigned{kGrad2}, unsigned{kLaplacian}, unsigned{kDiv | kGrad2Adjoint}}) {
      const FaceOperators sub = face_operators(m.V, m.F, which);
      EXPECT_EQ(sub.area, all.area) << m.name;
      EXPECT_EQ(sub.line_length, all.line_length) << m.name;
      EXPECT_EQ(sub.line_active, all.line_active) << m.name;
      for (const auto& [bit, field] : ops) {
        if (which & bit) EXPECT_TRUE(same(sub.*field, all.*field)) << m.name << " operator " << bit;
        else EXPECT_EQ((sub.*field).size(), 0) << m.name << " operator " << bit;
      }
    }
  }
}
