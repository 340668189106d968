#include "mesh_metrics.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "point_mesh_distance.h"
#include "vertex_update.h"

namespace mf {
namespace {
void check_basic(const MatrixXdR& V, const MatrixX3iR& F, const char* what) {
  const std::string w = std::string("denoising error: ") + what;
  require(V.rows() > 0 && V.cols() == 3, w + " must have vertices (#V by 3)");
  require(F.rows() > 0, w + " has no faces");
  require(V.allFinite(), w + " contains NaN or infinite coordinates");
  require((F.array() >= 0).all() && (F.array() < V.rows()).all(), w + " has face indices out of range");
}
}  // namespace

double msae(const Field3& N, const Field3& Nref) {
  require(N.rows() == Nref.rows() && N.rows() > 0, "msae: the two normal fields differ in size or are empty");
  double sum = 0;
  for (Eigen::Index f = 0; f < N.rows(); ++f) {
    const Eigen::Vector3d a = N.row(f), b = Nref.row(f);
    double ang;
    if (a.squaredNorm() == 0 && b.squaredNorm() == 0) ang = 0;
    else if (a.squaredNorm() == 0 || b.squaredNorm() == 0) ang = M_PI / 2;
    else ang = std::atan2(a.cross(b).norm(), a.dot(b));
    sum += ang * ang;
  }
  return sum / static_cast<double>(N.rows());
}

double msae(const MatrixXdR& V, const MatrixXdR& Vref, const MatrixX3iR& F) {
  check_basic(V, F, "the mesh");
  check_basic(Vref, F, "the reference");
  return msae(face_normals(V, F), face_normals(Vref, F));
}

double ev2(const MatrixXdR& V, const MatrixX3iR& F, const MatrixXdR& Vref, const MatrixX3iR& Fref) {
  check_basic(V, F, "the mesh");
  check_basic(Vref, Fref, "the reference");
  const Eigen::VectorXd s = face_areas(V, F);
  Eigen::VectorXd ring = Eigen::VectorXd::Zero(V.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ring[F(f, k)] += s[f];
  const Eigen::VectorXd d2 = squared_distances_to_mesh(V, Vref, Fref);
  const double total = 3 * s.sum();
  require(total > 0, "denoising error: the mesh has zero area");
  return std::sqrt(ring.dot(d2) / total);
}

double d_global(const MatrixXdR& V, const MatrixX3iR& F) {
  const Eigen::VectorXd s = face_areas(V, F);
  return s.maxCoeff() > 0 ? s.minCoeff() / s.maxCoeff() : 0.0;
}

double d_local(const MatrixXdR& V, const MatrixX3iR& F) {
  double r = std::numeric_limits<double>::infinity();
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    double lo = std::numeric_limits<double>::infinity(), hi = 0;
    for (int k = 0; k < 3; ++k) {
      const double l = (V.row(F(f, k)) - V.row(F(f, (k + 1) % 3))).norm();
      lo = std::min(lo, l);
      hi = std::max(hi, l);
    }
    r = std::min(r, hi > 0 ? lo / hi : 0.0);
  }
  return r;
}

Eigen::VectorXd face_normal_angles_deg(const Eigen::Ref<const MatrixXdR>& V, const Eigen::Ref<const MatrixXdR>& Vref,
                                       const MatrixX3iR& F) {
  require(V.cols() == 3 && Vref.cols() == 3, "normal angles: vertices must be #V by 3");
  require((F.array() >= 0).all() && (F.array() < std::min(V.rows(), Vref.rows())).all(),
          "normal angles: face indices out of range");
  auto normal = [&F](const Eigen::Ref<const MatrixXdR>& X, Eigen::Index f) {
    const Eigen::Vector3d a = X.row(F(f, 0)).transpose(), b = X.row(F(f, 1)).transpose(),
                          c = X.row(F(f, 2)).transpose();
    return Eigen::Vector3d((b - a).cross(c - a));
  };
  Eigen::VectorXd out(F.rows());
  Eigen::Index n = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = normal(V, f), b = normal(Vref, f);
    if (!(a.norm() > 0 && b.norm() > 0)) continue;
    out[n++] = std::atan2(a.cross(b).norm(), a.dot(b)) * (180.0 / M_PI);
  }
  out.conservativeResize(n);
  return out;
}

TopologyCounts topology_counts(const MatrixX3iR& F, Eigen::Index nv) {
  require((F.array() >= 0).all() && (F.array() < nv).all(), "topology: face indices out of range");
  const int n = static_cast<int>(nv);
  // Undirected edges bucketed by their smaller end (a counting sort: no n log n sort of all of
  // them), each bucket sorted, so equal edges are adjacent.
  std::vector<int> start(n + 1, 0), other(3 * F.rows());
  auto ends = [&F](Eigen::Index f, int k) { return std::minmax(F(f, k), F(f, (k + 1) % 3)); };
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++start[ends(f, k).first + 1];
  for (int u = 0; u < n; ++u) start[u + 1] += start[u];
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const auto [u, v] = ends(f, k);
      other[fill[u]++] = v;
    }
  // Union-find (path halving) over all edges and over the boundary edges.
  std::vector<int> all(n), boundary(n);
  std::iota(all.begin(), all.end(), 0);
  std::iota(boundary.begin(), boundary.end(), 0);
  auto find = [](std::vector<int>& p, int x) {
    while (p[x] != x) x = p[x] = p[p[x]];
    return x;
  };
  auto unite = [&find](std::vector<int>& p, int a, int b) {
    a = find(p, a), b = find(p, b);
    if (a != b) p[std::max(a, b)] = std::min(a, b);
  };
  std::vector<char> used(n, 0), on_boundary(n, 0);
  TopologyCounts t;
  int boundary_edges = 0;
  for (int u = 0; u < n; ++u) {
    std::sort(other.begin() + start[u], other.begin() + start[u + 1]);
    for (int i = start[u]; i < start[u + 1];) {
      const int v = other[i];
      int j = i;
      while (j < start[u + 1] && other[j] == v) ++j;
      used[u] = used[v] = 1;
      unite(all, u, v);
      if (j - i == 1) {
        ++boundary_edges;
        on_boundary[u] = on_boundary[v] = 1;
        unite(boundary, u, v);
      } else if (j - i > 2) {
        ++t.non_manifold_edges;
      }
      i = j;
    }
  }
  for (int u = 0; u < n; ++u) {
    t.components += used[u] && find(all, u) == u;
    t.boundary_loops += on_boundary[u] && find(boundary, u) == u;
  }
  t.closed = boundary_edges == 0 && t.non_manifold_edges == 0;
  return t;
}

DenoisingError denoising_error(const MatrixXdR& V, const MatrixX3iR& F, const MatrixXdR& Vref, const MatrixX3iR& Fref) {
  check_basic(V, F, "the mesh");
  check_basic(Vref, Fref, "the reference");
  // Coordinates near 1e-160 or 1e200: both meshes on the same exact power-of-two rescaling
  // (only E_v,2 is a length).
  MatrixXdR both(V.rows() + Vref.rows(), 3);
  both << V, Vref;
  if (const int ex = coordinate_rescale_exponent(both)) {
    DenoisingError e = denoising_error(times_pow2(V, -ex), F, times_pow2(Vref, -ex), Fref);
    e.ev2 = std::ldexp(e.ev2, ex);
    return e;
  }
  DenoisingError e;
  e.ev2 = ev2(V, F, Vref, Fref);
  // The reference's length on its own rescaling: the joint one above cannot help when the two
  // meshes are far apart in size (a reference 1e-300 times the mesh: its squared edge lengths
  // underflow and the mean edge length fell back to 1).
  const int er = coordinate_rescale_exponent(Vref);
  e.ev2_relative = e.ev2 / (er ? std::ldexp(mean_edge_length(times_pow2(Vref, -er), Fref), er)
                               : mean_edge_length(Vref, Fref));
  // Same faces (indices valid in both, checked above): isolated vertices do not matter.
  if (F.rows() == Fref.rows() && F == Fref) {
    const Field3 N = face_normals(V, F), Nref = face_normals(Vref, F);
    e.msae = msae(N, Nref);
    double sum = 0;
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      sum += std::atan2(N.row(f).cross(Nref.row(f)).norm(), N.row(f).dot(Nref.row(f)));
    e.mean_angle_deg = sum / static_cast<double>(F.rows()) * 180.0 / M_PI;
    e.foldovers = count_foldovers(V, F, Nref);
  }
  e.d_global = d_global(V, F);
  e.d_local = d_local(V, F);
  return e;
}

}  // namespace mf
