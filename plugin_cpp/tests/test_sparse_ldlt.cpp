// SparseLDLT: the same solution and fill as Eigen's SimplicialLDLT (a 2-D grid, a 3-D grid with
// wide separators, a dense matrix: supernodes of every width), refactorisation with new values,
// a matrix that is not positive definite, and cancellation between columns.
#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <random>
#include <tuple>
#include <vector>

#include "sparse_ldlt.h"

using namespace mf;

namespace {

/// I + w L on an n x n grid with its diagonals (L the graph Laplacian with random positive edge
/// weights): SPD, with the fill of a 2-D mesh. Both triangles stored.
Eigen::SparseMatrix<double> grid_system(int n, double w, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.1, 1.0);
  std::vector<Eigen::Triplet<double>> t;
  auto id = [n](int i, int j) { return i * n + j; };
  for (int i = 0; i < n * n; ++i) t.emplace_back(i, i, 1.0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (auto [di, dj] : {std::pair{0, 1}, {1, 0}, {1, 1}}) {
        if (i + di >= n || j + dj >= n) continue;
        const int a = id(i, j), b = id(i + di, j + dj);
        const double c = w * u(rng);
        t.emplace_back(a, a, c);
        t.emplace_back(b, b, c);
        t.emplace_back(a, b, -c);
        t.emplace_back(b, a, -c);
      }
  Eigen::SparseMatrix<double> A(n * n, n * n);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}

/// I + w L on an n x n x n grid (6 neighbours): separators of n^2 columns, dense blocks in L.
Eigen::SparseMatrix<double> cube_system(int n, double w, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.1, 1.0);
  std::vector<Eigen::Triplet<double>> t;
  auto id = [n](int i, int j, int k) { return (i * n + j) * n + k; };
  for (int i = 0; i < n * n * n; ++i) t.emplace_back(i, i, 1.0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        for (auto [di, dj, dk] : {std::tuple{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}) {
          if (i + di >= n || j + dj >= n || k + dk >= n) continue;
          const int a = id(i, j, k), b = id(i + di, j + dj, k + dk);
          const double c = w * u(rng);
          t.emplace_back(a, a, c);
          t.emplace_back(b, b, c);
          t.emplace_back(a, b, -c);
          t.emplace_back(b, a, -c);
        }
  Eigen::SparseMatrix<double> A(n * n * n, n * n * n);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}

/// M M^T + n I for a random n x n M, stored sparse: one supernode (several panel steps).
Eigen::SparseMatrix<double> dense_system(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  Eigen::MatrixXd M(n, n);
  for (Eigen::Index i = 0; i < M.size(); ++i) M.data()[i] = g(rng);
  const Eigen::MatrixXd D = M * M.transpose() + n * Eigen::MatrixXd::Identity(n, n);
  Eigen::SparseMatrix<double> A = D.sparseView(0.0, 0.0);
  A.makeCompressed();
  return A;
}

Eigen::MatrixXd random_rhs(Eigen::Index rows, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  Eigen::MatrixXd B(rows, 3);
  for (Eigen::Index i = 0; i < B.size(); ++i) B.data()[i] = g(rng);
  return B;
}

}  // namespace

TEST(SparseLDLT, SolvesLikeEigensSimplicialLDLT) {
  for (double w : {1e-3, 1.0, 1e3}) {  // the range of beta in l0 denoising
    const Eigen::SparseMatrix<double> A = grid_system(30, w, 1);
    const Eigen::MatrixXd B = random_rhs(A.rows(), 2);
    SparseLDLT ldlt;
    ldlt.analyze(A);
    ASSERT_TRUE(ldlt.factorize(A));
    const Eigen::MatrixXd X = ldlt.solve(B);
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> eigen(A);
    const Eigen::MatrixXd Xe = eigen.solve(B);
    EXPECT_LT((A * X - B).norm(), 1e-12 * B.norm() * (1 + w)) << w;
    EXPECT_LT((X - Xe).cwiseAbs().maxCoeff(), 1e-10 * Xe.cwiseAbs().maxCoeff()) << w;
    EXPECT_GT(ldlt.factor_nonzeros(), A.rows());  // a grid has fill
    EXPECT_LT(ldlt.factor_nonzeros(), 20 * A.nonZeros());  // AMD keeps it moderate
  }
}

TEST(SparseLDLT, MatchesTheScalarFactorOnWideSupernodes) {
  for (const Eigen::SparseMatrix<double>& A : {cube_system(12, 1.0, 11), dense_system(600, 12), grid_system(45, 10.0, 13)}) {
    const Eigen::MatrixXd B = random_rhs(A.rows(), 14);
    SparseLDLT ldlt;
    ldlt.analyze(A);
    ASSERT_TRUE(ldlt.factorize(A));
    const Eigen::MatrixXd X = ldlt.solve(B);
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> eigen(A);  // AMD too, without the postorder
    const Eigen::MatrixXd Xe = eigen.solve(B);
    EXPECT_LT((A * X - B).norm(), 1e-12 * B.norm() * A.rows());
    EXPECT_LT((X - Xe).cwiseAbs().maxCoeff(), 1e-10 * Xe.cwiseAbs().maxCoeff());
    // A postorder of the elimination tree keeps the fill: the same nonzeros as Eigen's L.
    const Eigen::SparseMatrix<double> L = eigen.matrixL();
    EXPECT_EQ(ldlt.factor_nonzeros(), L.nonZeros() - A.rows()) << A.rows();
  }
}

TEST(SparseLDLT, SameBitsOnEveryThreadCount) {
  // A 3-D grid has wide separators (chunked products above the task split), a fine 2-D grid
  // many subtrees (the tasks).
  for (const Eigen::SparseMatrix<double>& A : {cube_system(20, 3.0, 21), grid_system(80, 1.0, 22)}) {
    const Eigen::MatrixXd B = random_rhs(A.rows(), 23);
    SparseLDLT ldlt;
    ldlt.analyze(A);
    ASSERT_TRUE(ldlt.factorize(A, nullptr, 1));
    const Eigen::MatrixXd X1 = ldlt.solve(B);
    EXPECT_LT((A * X1 - B).norm(), 1e-12 * B.norm() * A.rows());
    for (int threads : {2, 3, 4}) {
      ASSERT_TRUE(ldlt.factorize(A, nullptr, threads));
      EXPECT_TRUE((ldlt.solve(B).array() == X1.array()).all()) << threads << " threads, n = " << A.rows();
      EXPECT_TRUE((ldlt.solve(B, threads).array() == X1.array()).all()) << threads << " threads, n = " << A.rows();
    }
  }
}

TEST(SparseLDLT, RefactorisesNewValuesOnTheSamePattern) {
  Eigen::SparseMatrix<double> A = grid_system(12, 1.0, 3);
  const Eigen::MatrixXd B = random_rhs(A.rows(), 4);
  SparseLDLT ldlt;
  ldlt.analyze(A);
  ASSERT_TRUE(ldlt.factorize(A));
  const Eigen::MatrixXd X1 = ldlt.solve(B);
  const Eigen::SparseMatrix<double> A2 = grid_system(12, 50.0, 5);  // same pattern, other values
  ASSERT_TRUE(ldlt.factorize(A2));
  EXPECT_LT((A2 * ldlt.solve(B) - B).norm(), 1e-11 * B.norm() * 50);
  ASSERT_TRUE(ldlt.factorize(A));  // and back: the same bits as the first time
  EXPECT_TRUE((ldlt.solve(B).array() == X1.array()).all());
}

TEST(SparseLDLT, ReportsAMatrixThatIsNotPositiveDefinite) {
  Eigen::SparseMatrix<double> A = grid_system(8, 1.0, 6);
  SparseLDLT ldlt;
  ldlt.analyze(A);
  Eigen::SparseMatrix<double> bad = A;
  bad.coeffRef(10, 10) = -100.0;
  EXPECT_FALSE(ldlt.factorize(bad));
  Eigen::SparseMatrix<double> nan = A;
  nan.coeffRef(3, 3) = std::nan("");
  EXPECT_FALSE(ldlt.factorize(nan));
  EXPECT_FALSE(ldlt.factorize(bad, nullptr, 2));  // a failure inside a task
  EXPECT_FALSE(ldlt.factorize(nan, nullptr, 2));
  ASSERT_TRUE(ldlt.factorize(A));  // a failed call leaves nothing behind
  const Eigen::MatrixXd B = random_rhs(A.rows(), 7);
  EXPECT_LT((A * ldlt.solve(B) - B).norm(), 1e-12 * B.norm());
  Eigen::SparseMatrix<double> other = grid_system(9, 1.0, 6);
  EXPECT_THROW(ldlt.factorize(other), std::invalid_argument);
}

TEST(SparseLDLT, StopsBetweenColumnsWhenCancelled) {
  const Eigen::SparseMatrix<double> A = grid_system(40, 1.0, 8);  // 1600 columns
  SparseLDLT ldlt;
  ldlt.analyze(A);
  int calls = 0;
  Progress stop([&](int, std::string_view) { return ++calls < 5; }, 0.0);
  EXPECT_THROW(ldlt.factorize(A, &stop), Cancelled);
  EXPECT_EQ(calls, 5);  // the fifth tick, long before the 1600th column
  Progress go([&](int, std::string_view) { return true; }, 0.0);
  ASSERT_TRUE(ldlt.factorize(A, &go));  // a cancelled factorisation leaves nothing behind
  calls = 0;
  Progress stop2([&](int, std::string_view) { return ++calls < 5; }, 0.0);
  EXPECT_THROW(ldlt.factorize(A, &stop2, 2), Cancelled);  // the same with two threads
  EXPECT_EQ(calls, 5);
  ASSERT_TRUE(ldlt.factorize(A, &go, 2));
  const Eigen::MatrixXd B = random_rhs(A.rows(), 9);
  EXPECT_LT((A * ldlt.solve(B) - B).norm(), 1e-12 * B.norm());
}
