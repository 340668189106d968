// kNN graph invariants: symmetric, no self loops, no duplicates, guarded weights.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "graph.h"
#include "locality_order.h"

using mf::MatrixXdR;

static MatrixXdR random_points(int n, int d, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  MatrixXdR P(n, d);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < d; ++j) P(i, j) = g(rng);
  return P;
}

TEST(KnnGraph, SymmetricSimpleAndWeighted) {
  MatrixXdR P = random_points(500, 3, 1);
  mf::Graph g = mf::knn_graph(P, {});
  std::set<std::pair<int, int>> seen;
  for (long long e = 0; e < g.num_edges(); ++e) {
    ASSERT_LT(g.src[e], g.dst[e]);
    ASSERT_TRUE(seen.insert({g.src[e], g.dst[e]}).second);
    double d2 = (P.row(g.src[e]) - P.row(g.dst[e])).squaredNorm();
    EXPECT_NEAR(g.w[e], 1.0 / d2, 1e-9 / d2);
  }
  // Every point has at least k neighbours after symmetrisation; CSR lists both directions.
  for (int u = 0; u < g.n; ++u) {
    EXPECT_GE(g.offset[u + 1] - g.offset[u], 8);
    for (long long s = g.offset[u]; s < g.offset[u + 1]; ++s) {
      int e = g.edge[s];
      EXPECT_TRUE((g.src[e] == u && g.dst[e] == g.nbr[s]) || (g.dst[e] == u && g.src[e] == g.nbr[s]));
      if (s > g.offset[u]) EXPECT_LT(g.nbr[s - 1], g.nbr[s]);
    }
  }
}

TEST(KnnGraph, CoincidentPointsGetFiniteWeights) {
  MatrixXdR P = random_points(100, 2, 2);
  MatrixXdR Q(200, 2);
  Q << P, P;
  mf::Graph g = mf::knn_graph(Q, {});
  for (double w : g.w) EXPECT_TRUE(std::isfinite(w));
  double cap = 1.0 / std::pow(0.01 * g.mean_edge_length, 2);
  for (double w : g.w) EXPECT_LE(w, cap * (1 + 1e-12));
}

TEST(KnnGraph, BadInput) {
  EXPECT_THROW(mf::knn_graph(MatrixXdR(0, 3), {}), std::invalid_argument);
  MatrixXdR P = random_points(5, 3, 3);
  EXPECT_THROW(mf::knn_graph(P, {}), std::invalid_argument);  // k = 8 >= 5 points
  P(2, 1) = std::nan("");
  mf::KnnGraphOptions o;
  o.k = 2;
  EXPECT_THROW(mf::knn_graph(P, o), std::invalid_argument);
}

TEST(ConnectedComponents, TwoBlobs) {
  MatrixXdR P(40, 3);
  P << random_points(20, 3, 4), (random_points(20, 3, 5).array() + 100).matrix();
  mf::Graph g = mf::knn_graph(P, {});
  int count = 0;
  auto label = mf::connected_components(g, &count);
  EXPECT_EQ(count, 2);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(label[i], 0);
  for (int i = 20; i < 40; ++i) EXPECT_EQ(label[i], 1);
}

// The locality order (Morton codes, radix-sorted) is the order std::sort gives the (code, index)
// pairs, with repeated points (equal codes) and in 1, 2 and 3 dimensions.
TEST(LocalityOrder, IsTheSortedMortonOrder) {
  for (int d : {1, 2, 3}) {
    MatrixXdR P = random_points(5000, d, 11 + d);
    for (int i = 0; i < 500; ++i) P.row(4999 - i) = P.row(i);  // repeated points
    const std::vector<uint64_t> code = mf::morton_codes(P);
    std::vector<std::pair<uint64_t, int>> key;
    for (int i = 0; i < 5000; ++i) key.emplace_back(code[i], i);
    std::sort(key.begin(), key.end());
    std::vector<int> want;
    for (const auto& k : key) want.push_back(k.second);
    EXPECT_EQ(mf::locality_order(P), want) << d << " dimensions";
    EXPECT_GT(std::set<uint64_t>(code.begin(), code.end()).size(), 4000u);  // the codes do tell points apart
  }
  EXPECT_TRUE(mf::locality_order(MatrixXdR(0, 3)).empty());
}
