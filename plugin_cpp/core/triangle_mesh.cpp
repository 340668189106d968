#include "triangle_mesh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace mf {

void check_mesh_input(const MatrixXdR& V, const MatrixX3iR& F, const std::string& who) {
  const std::string pre = who + ": ";
  require(V.rows() > 0, pre + "the mesh has no vertices");
  require(V.cols() == 3, pre + "V must be #V by 3, got " + std::to_string(V.cols()) + " columns");
  require(F.rows() > 0, pre + "the mesh has no faces (a point cloud cannot be denoised here)");
  require(V.rows() < (1LL << 31) - 1 && F.rows() < (1LL << 29), pre + "mesh too large for 32-bit indices");
  require(V.allFinite(), pre + "V contains NaN or infinite coordinates");
  const int nv = static_cast<int>(V.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int i = F(f, k);
      if (i < 0 || i >= nv)
        throw std::invalid_argument(pre + "face " + std::to_string(f) + " has vertex index " +
                                    std::to_string(i) + " outside [0, " + std::to_string(nv) + ")");
    }
}

bool is_degenerate_face(const MatrixXdR& V, const MatrixX3iR& F, Eigen::Index f) {
  if (F(f, 0) == F(f, 1) || F(f, 1) == F(f, 2) || F(f, 0) == F(f, 2)) return true;
  const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
  const double twice_area = (b - a).cross(c - a).norm();
  const double scale = (b - a).squaredNorm() + (c - b).squaredNorm() + (a - c).squaredNorm();
  return !(twice_area > 1e-12 * scale);
}

MeshTopology mesh_topology(const MatrixXdR& V, const MatrixX3iR& F, const std::string& who,
                           bool reject_degenerate, const std::vector<int>* face_ids) {
  const std::string pre = who + ": ";
  // Faces as the messages name them: the caller's numbering when F is a subset of its faces.
  auto name = [face_ids](int f) { return std::to_string(face_ids ? (*face_ids)[static_cast<size_t>(f)] : f); };
  check_mesh_input(V, F, who);
  const int nv = static_cast<int>(V.rows()), nf = static_cast<int>(F.rows());
  for (int f = 0; f < nf; ++f) {
    if (F(f, 0) == F(f, 1) || F(f, 1) == F(f, 2) || F(f, 0) == F(f, 2))
      throw std::invalid_argument(pre + "face " + name(f) + " repeats a vertex");
    if (reject_degenerate && is_degenerate_face(V, F, f))
      throw std::invalid_argument(pre + "face " + name(f) +
                                  " has zero area (degenerate triangle); remove degenerate faces first");
  }

  MeshTopology t;
  t.num_vertices = nv;
  t.num_faces = nf;
  // Half-edges keyed by their undirected edge; sorting gives a deterministic edge numbering.
  struct Half {
    uint64_t key;
    int face, local;
  };
  std::vector<Half> half(static_cast<size_t>(nf) * 3);
  {
    // In the order of (key, face, local): half 3 f + k is face f's edge k, so position order is
    // (face, local) order.
    std::vector<uint64_t> keys(half.size());
    for (int f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) {
        const uint64_t a = static_cast<uint32_t>(F(f, (k + 1) % 3)), b = static_cast<uint32_t>(F(f, (k + 2) % 3));
        keys[3 * static_cast<size_t>(f) + k] = std::min(a, b) << 32 | std::max(a, b);
      }
    const std::vector<uint32_t> order = order_by_edge_key(keys);
    for (size_t i = 0; i < half.size(); ++i)
      half[i] = {keys[order[i]], static_cast<int>(order[i] / 3), static_cast<int>(order[i] % 3)};
  }
  t.face_edges.resize(nf, 3);
  t.face_edge_sign.resize(nf, 3);
  t.face_neighbors.setConstant(nf, 3, -1);
  std::vector<std::array<int, 4>> edges;  // a, b, f0, f1
  edges.reserve(half.size() / 2 + 8);
  for (size_t i = 0; i < half.size();) {
    size_t j = i;
    while (j < half.size() && half[j].key == half[i].key) ++j;
    const int a = static_cast<int>(half[i].key >> 32), b = static_cast<int>(half[i].key & 0xffffffffu);
    if (j - i > 2)
      throw std::invalid_argument(pre + "edge (" + std::to_string(a) + ", " + std::to_string(b) + ") is shared by " +
                                  std::to_string(j - i) + " faces (non-manifold edge); split it first");
    const int e = static_cast<int>(edges.size());
    std::array<int, 4> rec{a, b, half[i].face, -1};
    for (size_t h = i; h < j; ++h) {
      const int f = half[h].face, k = half[h].local;
      t.face_edges(f, k) = e;
      t.face_edge_sign(f, k) = (F(f, (k + 1) % 3) == a) ? 1 : -1;
    }
    if (j - i == 2) {
      const int f0 = half[i].face, k0 = half[i].local, f1 = half[i + 1].face, k1 = half[i + 1].local;
      if (t.face_edge_sign(f0, k0) == t.face_edge_sign(f1, k1))
        throw std::invalid_argument(pre + "faces " + name(f0) + " and " + name(f1) +
                                    " run along their shared edge (" + std::to_string(a) + ", " + std::to_string(b) +
                                    ") in the same direction: orient the faces consistently first");
      if (f0 == f1)
        throw std::invalid_argument(pre + "face " + name(f0) + " uses edge twice");
      rec[3] = f1;
      t.face_neighbors(f0, k0) = f1;
      t.face_neighbors(f1, k1) = f0;
    }
    edges.push_back(rec);
    i = j;
  }
  t.num_edges = static_cast<int>(edges.size());
  t.edges.resize(t.num_edges, 2);
  t.edge_faces.resize(t.num_edges, 2);
  for (int e = 0; e < t.num_edges; ++e) {
    t.edges(e, 0) = edges[e][0];
    t.edges(e, 1) = edges[e][1];
    t.edge_faces(e, 0) = edges[e][2];
    t.edge_faces(e, 1) = edges[e][3];
  }
  t.vertex_valence.assign(nv, 0);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) ++t.vertex_valence[F(f, k)];
  return t;
}

Field3 face_normals(const MatrixXdR& V, const MatrixX3iR& F) {
  Field3 N(F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double len = n.norm();
    N.row(f) = len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
  }
  return N;
}

Eigen::VectorXd face_areas(const MatrixXdR& V, const MatrixX3iR& F) {
  Eigen::VectorXd s(F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    s[f] = 0.5 * (b - a).cross(c - a).norm();
  }
  return s;
}

std::vector<uint32_t> order_by_edge_key(const std::vector<uint64_t>& keys) {
  uint64_t top = 0;
  for (uint64_t k : keys) top = std::max(top, k >> 32);
  std::vector<uint32_t> start(keys.empty() ? 1 : static_cast<size_t>(top) + 2, 0);
  for (uint64_t k : keys) ++start[static_cast<size_t>(k >> 32) + 1];
  for (size_t a = 1; a < start.size(); ++a) start[a] += start[a - 1];
  std::vector<uint32_t> order(keys.size());
  {
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (size_t i = 0; i < keys.size(); ++i) order[fill[static_cast<size_t>(keys[i] >> 32)]++] = static_cast<uint32_t>(i);
  }
  // Positions increase within a bucket (filled in order), so a stable sort by key is the order
  // of (key, position); insertion for the usual few, stable_sort for a fan's apex.
  const auto by_key = [&keys](uint32_t x, uint32_t y) { return keys[x] < keys[y]; };
  for (size_t a = 0; a + 1 < start.size(); ++a) {
    uint32_t* b = order.data() + start[a];
    uint32_t* e = order.data() + start[a + 1];
    if (e - b > 32) {
      std::stable_sort(b, e, by_key);
      continue;
    }
    for (uint32_t* i = b + 1; i < e; ++i)
      for (uint32_t* j = i; j > b && by_key(j[0], j[-1]); --j) std::swap(j[0], j[-1]);
  }
  return order;
}

double mean_edge_length(const MatrixXdR& V, const MatrixX3iR& F) {
  std::vector<uint64_t> keys;
  keys.reserve(static_cast<size_t>(F.rows()) * 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const uint64_t a = static_cast<uint32_t>(F(f, k)), b = static_cast<uint32_t>(F(f, (k + 1) % 3));
      if (a != b) keys.push_back(std::min(a, b) << 32 | std::max(a, b));
    }
  // The distinct keys in increasing order: the lengths are added in the same order as before.
  double sum = 0;
  size_t distinct = 0;
  uint64_t last = 0;
  for (uint32_t i : order_by_edge_key(keys)) {
    const uint64_t k = keys[i];
    if (distinct > 0 && k == last) continue;
    last = k;
    ++distinct;
    const Eigen::Index a = static_cast<Eigen::Index>(k >> 32), b = static_cast<Eigen::Index>(k & 0xffffffffu);
    sum += (V.row(a) - V.row(b)).norm();
  }
  return (distinct == 0 || !(sum > 0)) ? 1.0 : sum / static_cast<double>(distinct);
}

int coordinate_rescale_exponent(const MatrixXdR& V) {
  if (V.size() == 0 || !V.allFinite()) return 0;
  const double max_abs = V.cwiseAbs().maxCoeff();
  const double extent = (V.colwise().maxCoeff() - V.colwise().minCoeff()).maxCoeff();
  // Equal points have no extent to scale by, but their sums overflow far from 0 (103 equal
  // points at 1e308 had a NaN mean): scale them by |x| / 2 instead, so that 2^e <= |x| and a
  // length of 1 in the rescaled frame (the fallback scale of equal points) maps back finite.
  return rescale_exponent(max_abs, extent == 0 && max_abs >= 1e100 ? 0.5 * max_abs : extent);
}

MatrixXdR times_pow2(const MatrixXdR& X, int e) {
  return X.unaryExpr([e](double x) { return std::ldexp(x, e); });
}

MatrixXdR normalised_vertices(const MatrixXdR& V, const MatrixX3iR& F, double* h, Eigen::RowVector3d* centre) {
  *h = mean_edge_length(V, F);
  std::vector<char> used(static_cast<size_t>(V.rows()), 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) used[static_cast<size_t>(F(f, k))] = 1;
  Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
  long long count = 0;
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    if (used[static_cast<size_t>(v)]) c += V.row(v), ++count;
  if (count > 0) c /= static_cast<double>(count);
  if (centre) *centre = c;
  return (V.rowwise() - c) / *h;
}

}  // namespace mf
