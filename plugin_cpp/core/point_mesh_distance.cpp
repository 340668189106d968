#include "point_mesh_distance.h"

#include <algorithm>
#include <exception>
#include <limits>
#include <numeric>
#include <optional>
#include <utility>

#include "common.h"
#include "locality_order.h"
#include "threads.h"

namespace mf {

namespace {
// Ericson, Real-Time Collision Detection, 5.1.5 (closest point on a triangle by Voronoi regions).
// Inlined into the tree's queries, where it is a fifth of the time.
inline __attribute__((always_inline)) Eigen::Vector3d closest_point(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double den = d1 - d3;
    return den > 0 ? Eigen::Vector3d(a + (d1 / den) * ab) : a;
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double den = d2 - d6;
    return den > 0 ? Eigen::Vector3d(a + (d2 / den) * ac) : a;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double den = (d4 - d3) + (d5 - d6);
    return den > 0 ? Eigen::Vector3d(b + ((d4 - d3) / den) * (c - b)) : b;
  }
  const double sum = va + vb + vc;
  if (!(sum > 0)) {  // degenerate triangle: nearest of the three edges
    auto seg = [&](const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
      const Eigen::Vector3d d = v - u;
      const double l2 = d.squaredNorm();
      const double t = l2 > 0 ? std::clamp((p - u).dot(d) / l2, 0.0, 1.0) : 0.0;
      return Eigen::Vector3d(u + t * d);
    };
    Eigen::Vector3d best = seg(a, b);
    for (const Eigen::Vector3d& q : {seg(b, c), seg(c, a)})
      if ((q - p).squaredNorm() < (best - p).squaredNorm()) best = q;
    return best;
  }
  const double v = vb / sum, w = vc / sum;
  return a + ab * v + ac * w;
}
}  // namespace

Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return closest_point(p, a, b, c);
}

namespace {
constexpr int kLeafSize = 4;
// Subtrees below this depth are built as tasks: 16 of them, whatever the thread count.
constexpr int kTaskDepth = 4;

// Nodes of the tree over m triangles (median splits down to leaves of at most kLeafSize): a
// function of m alone, so every node's id is known before it is built (preorder: the left
// child is id + 1, the right one follows the left subtree), and the layout does not depend on
// the thread count.
int node_count(int m) { return m <= kLeafSize ? 1 : 1 + node_count(m / 2) + node_count(m - m / 2); }
}  // namespace

struct TriangleTree::Build {
  const Eigen::Ref<const MatrixXdR>& V;
  const MatrixX3iR& F;
  std::vector<Eigen::Vector3d> sum;  // a + b + c of each face: the split key
  std::vector<int> order;            // tri_[i] will be face order[i]
};

TriangleTree::TriangleTree(const Eigen::Ref<const MatrixXdR>& V, const MatrixX3iR& F) {
  require(F.rows() > 0, "distance to mesh: the reference mesh has no faces");
  const int nf = static_cast<int>(F.rows());
  Build in{V, F, std::vector<Eigen::Vector3d>(nf), std::vector<int>(nf)};
  for (int f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k)
      require(F(f, k) >= 0 && F(f, k) < V.rows(), "distance to mesh: face index out of range");
    in.sum[f] = (V.row(F(f, 0)) + V.row(F(f, 1)) + V.row(F(f, 2))).transpose();
  }
  std::iota(in.order.begin(), in.order.end(), 0);
  nodes_.resize(node_count(nf));
  tri_.resize(nf);
#pragma omp parallel num_threads(scoped_threads())
#pragma omp single
  build(in, 0, 0, nf, 0);
}

void TriangleTree::build(Build& in, int id, int begin, int end, int depth) {
  Node& n = nodes_[id];
  if (end - begin <= kLeafSize) {
    n.begin = begin;
    n.end = end;
    n.lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    n.hi = -n.lo;
    for (int i = begin; i < end; ++i) {
      const int f = in.order[i];
      Triangle& t = tri_[i];
      t = {in.V.row(in.F(f, 0)).transpose(), in.V.row(in.F(f, 1)).transpose(), in.V.row(in.F(f, 2)).transpose()};
      n.lo = n.lo.cwiseMin(t.a).cwiseMin(t.b).cwiseMin(t.c);
      n.hi = n.hi.cwiseMax(t.a).cwiseMax(t.b).cwiseMax(t.c);
    }
    return;
  }
  // Median split along the axis of widest spread of the keys.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (int i = begin; i < end; ++i) {
    lo = lo.cwiseMin(in.sum[in.order[i]]);
    hi = hi.cwiseMax(in.sum[in.order[i]]);
  }
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const int mid = begin + (end - begin) / 2;
  std::nth_element(in.order.begin() + begin, in.order.begin() + mid, in.order.begin() + end, [&](int x, int y) {
    const double cx = in.sum[x][axis], cy = in.sum[y][axis];
    return cx != cy ? cx < cy : x < y;
  });
  n.left = id + 1;
  n.right = id + 1 + node_count(mid - begin);
  if (depth < kTaskDepth) {  // disjoint ranges of order, tri_ and nodes_
#pragma omp task default(shared)
    build(in, n.left, begin, mid, depth + 1);
#pragma omp task default(shared)
    build(in, n.right, mid, end, depth + 1);
#pragma omp taskwait
  } else {
    build(in, n.left, begin, mid, depth + 1);
    build(in, n.right, mid, end, depth + 1);
  }
  n.lo = nodes_[n.left].lo.cwiseMin(nodes_[n.right].lo);
  n.hi = nodes_[n.left].hi.cwiseMax(nodes_[n.right].hi);
}

double TriangleTree::squared_distance(const Eigen::Vector3d& p, int& hint) const {
  auto box_d2 = [&](const Node& n) {
    return (n.lo - p).cwiseMax(p - n.hi).cwiseMax(0.0).squaredNorm();
  };
  auto tri_d2 = [&](int i) {
    const Triangle& t = tri_[i];
    return (closest_point(p, t.a, t.b, t.c) - p).squaredNorm();
  };
  double best = std::numeric_limits<double>::infinity();
  int nearest = -1;
  if (hint >= 0 && hint < static_cast<int>(tri_.size())) {
    best = tri_d2(hint);
    nearest = hint;
  }
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (box_d2(n) >= best) continue;
    if (n.left < 0) {
      for (int i = n.begin; i < n.end; ++i) {
        const double d = tri_d2(i);
        if (d < best) {
          best = d;
          nearest = i;
        }
      }
      continue;
    }
    const double dl = box_d2(nodes_[n.left]), dr = box_d2(nodes_[n.right]);
    // Visit the nearer child first (pushed last).
    if (dl < dr) {
      if (dr < best) stack[top++] = n.right;
      if (dl < best) stack[top++] = n.left;
    } else {
      if (dl < best) stack[top++] = n.left;
      if (dr < best) stack[top++] = n.right;
    }
  }
  hint = nearest;
  return best;
}

namespace {
// Z-order: a thread's static chunk is then a compact region, and each query's hint (the
// previous one's nearest triangle) is close. Non-finite points keep the input order.
std::vector<int> query_order(const Eigen::Ref<const MatrixXdR>& P) {
  if (P.allFinite()) return locality_order(P);
  std::vector<int> order(P.rows());
  std::iota(order.begin(), order.end(), 0);
  return order;
}
}  // namespace

Eigen::VectorXd squared_distances_to_mesh(const Eigen::Ref<const MatrixXdR>& P, const Eigen::Ref<const MatrixXdR>& V,
                                          const MatrixX3iR& F) {
  const TriangleTree tree(V, F);
  const Eigen::Index n = P.rows();
  Eigen::VectorXd d(n);
  const std::vector<int> order = query_order(P);
#pragma omp parallel num_threads(scoped_threads())
  {
    int hint = -1;
#pragma omp for schedule(static)
    for (Eigen::Index i = 0; i < n; ++i) {
      const int q = order[i];
      d[q] = tree.squared_distance(P.row(q).transpose(), hint);
    }
  }
  return d;
}

MatrixXdR vertices_and_centroids(const Eigen::Ref<const MatrixXdR>& V, const MatrixX3iR& F) {
  const Eigen::Index nv = V.rows(), nf = F.rows();
  MatrixXdR S(nv + nf, 3);
  S.topRows(nv) = V;
  require((F.array() >= 0).all() && (F.array() < nv).all(), "distance to mesh: face index out of range");
  for (Eigen::Index f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k)
      S(nv + f, k) = (V(F(f, 0), k) + V(F(f, 1), k) + V(F(f, 2), k)) / 3;  // numpy's mean, bit for bit
  return S;
}

std::pair<Eigen::VectorXd, Eigen::VectorXd> squared_distances_both_ways(const Eigen::Ref<const MatrixXdR>& VA,
                                                                        const MatrixX3iR& FA,
                                                                        const Eigen::Ref<const MatrixXdR>& VB,
                                                                        const MatrixX3iR& FB) {
  struct Side {  // a mesh: its samples, its tree, and the order of its samples' queries
    const Eigen::Ref<const MatrixXdR>& V;
    const MatrixX3iR& F;
    MatrixXdR samples;
    std::optional<TriangleTree> tree;
    std::vector<int> order;
    std::exception_ptr failed;  // an exception must not leave an OpenMP block (bad_alloc)
  } side[2] = {{VA, FA, {}, {}, {}, {}}, {VB, FB, {}, {}, {}, {}}};
  // Each side's set-up on a thread of its own: alone, each has serial stretches (the top of the
  // tree, the sort) that would leave the other thread idle.
#pragma omp parallel for schedule(static, 1) num_threads(scoped_threads())
  for (int s = 0; s < 2; ++s) try {
      const ThreadScope one(1);
      side[s].samples = vertices_and_centroids(side[s].V, side[s].F);
      side[s].tree.emplace(side[s].V, side[s].F);
      side[s].order = query_order(side[s].samples);
    } catch (...) {
      side[s].failed = std::current_exception();
    }
  for (const Side& x : side)
    if (x.failed) std::rethrow_exception(x.failed);
  const Eigen::Index na = side[0].samples.rows(), n = na + side[1].samples.rows();
  Eigen::VectorXd d[2] = {Eigen::VectorXd(na), Eigen::VectorXd(n - na)};
#pragma omp parallel num_threads(scoped_threads())
  {
    int hint = -1, s = 0;  // a hint is a triangle of the tree of the previous query's side
    // Dynamic chunks: the two directions cost differently (a noisy surface's samples against
    // a clean one take longer than the converse); who runs a query never changes its value.
#pragma omp for schedule(dynamic, 8192)
    for (Eigen::Index i = 0; i < n; ++i) {
      if ((i < na ? 0 : 1) != s) hint = -1, s = 1 - s;
      const int q = side[s].order[s == 0 ? i : i - na];
      d[s][q] = side[1 - s].tree->squared_distance(side[s].samples.row(q).transpose(), hint);
    }
  }
  return {std::move(d[0]), std::move(d[1])};
}

}  // namespace mf
