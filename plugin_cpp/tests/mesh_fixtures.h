// Small meshes generated in code for the denoising tests: closed, with boundary, irregular,
// several components; and a point cloud for the Cut Pursuit tests.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "graph.h"

namespace mf_test {

struct TestMesh {
  std::string name;
  mf::MatrixXdR V;
  mf::MatrixX3iR F;
};

/// Torus with n x m quads split into triangles (closed, genus 1).
inline TestMesh torus(int n, int m, double R = 3, double r = 1) {
  TestMesh t{"torus", mf::MatrixXdR(n * m, 3), mf::MatrixX3iR(2 * n * m, 3)};
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * M_PI * i / n, v = 2 * M_PI * j / m;
      t.V.row(i * m + j) << (R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v);
    }
  int f = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const int a = i * m + j, b = ((i + 1) % n) * m + j, c = ((i + 1) % n) * m + (j + 1) % m, d = i * m + (j + 1) % m;
      t.F.row(f++) << a, b, c;
      t.F.row(f++) << a, c, d;
    }
  return t;
}

/// Planar grid [0, nx] x [0, ny] (with boundary), z = height(x, y).
template <class H>
TestMesh grid(int nx, int ny, H height, double jitter = 0, unsigned seed = 1) {
  TestMesh t{"grid", mf::MatrixXdR((nx + 1) * (ny + 1), 3), mf::MatrixX3iR(2 * nx * ny, 3)};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-jitter, jitter);
  for (int i = 0; i <= nx; ++i)
    for (int j = 0; j <= ny; ++j) {
      double x = i, y = j;
      if (i > 0 && i < nx && j > 0 && j < ny) {
        x += U(rng);
        y += U(rng);
      }
      t.V.row(i * (ny + 1) + j) << x, y, height(x, y);
    }
  int f = 0;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const int a = i * (ny + 1) + j, b = (i + 1) * (ny + 1) + j, c = (i + 1) * (ny + 1) + j + 1, d = i * (ny + 1) + j + 1;
      if ((i + j) % 2) {
        t.F.row(f++) << a, b, c;
        t.F.row(f++) << a, c, d;
      } else {
        t.F.row(f++) << a, b, d;
        t.F.row(f++) << b, c, d;
      }
    }
  return t;
}

/// Icosphere-like closed irregular mesh: an octahedron subdivided once and pushed to the
/// sphere, with vertices jittered (irregular triangles).
inline TestMesh irregular_sphere(int levels = 2, double jitter = 0.15, unsigned seed = 3) {
  std::vector<Eigen::Vector3d> P = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  std::vector<Eigen::Vector3i> T = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (int l = 0; l < levels; ++l) {
    std::vector<Eigen::Vector3i> T2;
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      P.push_back((P[a] + P[b]).normalized());
      return mid[key] = static_cast<int>(P.size()) - 1;
    };
    for (const auto& t : T) {
      const int ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
      T2.push_back({t[0], ab, ca});
      T2.push_back({ab, t[1], bc});
      T2.push_back({ca, bc, t[2]});
      T2.push_back({ab, bc, ca});
    }
    T = T2;
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-jitter, jitter);
  TestMesh m{"irregular_sphere", mf::MatrixXdR(P.size(), 3), mf::MatrixX3iR(T.size(), 3)};
  for (size_t i = 0; i < P.size(); ++i) {
    Eigen::Vector3d q = P[i] + Eigen::Vector3d(U(rng), U(rng), U(rng)) * 0.3;
    m.V.row(i) = q.normalized() * (1.0 + U(rng));
  }
  for (size_t f = 0; f < T.size(); ++f) m.F.row(f) = T[f].transpose();
  return m;
}

/// Two disjoint components: a torus and a jittered grid shifted away.
inline TestMesh two_components() {
  TestMesh a = torus(8, 6), b = grid(5, 4, [](double x, double y) { return 0.1 * x * y; }, 0.2);
  TestMesh t{"two_components", mf::MatrixXdR(a.V.rows() + b.V.rows(), 3), mf::MatrixX3iR(a.F.rows() + b.F.rows(), 3)};
  t.V << a.V, (b.V.rowwise() + Eigen::RowVector3d(10, 0, 0));
  t.F << a.F, (b.F.array() + static_cast<int>(a.V.rows())).matrix();
  return t;
}

inline std::vector<TestMesh> all_meshes() {
  std::vector<TestMesh> v;
  v.push_back(torus(12, 8));
  TestMesh g = grid(7, 6, [](double x, double y) { return 0.05 * x * x - 0.1 * y; });
  g.name = "grid";
  v.push_back(g);
  TestMesh gi = grid(9, 8, [](double x, double y) { return std::sin(0.5 * x) * std::cos(0.4 * y); }, 0.3);
  gi.name = "irregular_grid";
  v.push_back(gi);
  v.push_back(irregular_sphere());
  v.push_back(two_components());
  return v;
}

/// Unit cube, closed, with sharp edges: n x n quads per side, outward oriented.
inline TestMesh cube(int n) {
  std::vector<Eigen::RowVector3d> P;
  std::vector<Eigen::RowVector3i> T;
  std::map<std::tuple<int, int, int>, int> id;
  auto vid = [&](int x, int y, int z) {
    auto key = std::make_tuple(x, y, z);
    auto it = id.find(key);
    if (it != id.end()) return it->second;
    P.emplace_back(x / double(n), y / double(n), z / double(n));
    return id[key] = static_cast<int>(P.size()) - 1;
  };
  // For each of 6 faces: axis a fixed at 0 or n, outward orientation.
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side)
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          auto pt = [&](int u, int v) {
            int c[3];
            c[axis] = side * n;
            c[(axis + 1) % 3] = u;
            c[(axis + 2) % 3] = v;
            return vid(c[0], c[1], c[2]);
          };
          int a = pt(i, j), b = pt(i + 1, j), c = pt(i + 1, j + 1), d = pt(i, j + 1);
          if (side == 0) std::swap(b, d);
          T.emplace_back(a, b, c);
          T.emplace_back(a, c, d);
        }
  TestMesh m{"cube", mf::MatrixXdR(P.size(), 3), mf::MatrixX3iR(T.size(), 3)};
  for (size_t i = 0; i < P.size(); ++i) m.V.row(i) = P[i];
  for (size_t f = 0; f < T.size(); ++f) m.F.row(f) = T[f];
  return m;
}

/// n points on a wavy sheet with a step (z = sin(a)/2 + 0.3 [a > 0] + noise): parts of every size.
inline mf::MatrixXdR wavy_step_cloud(int n, unsigned seed, double noise = 0.02) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> N;
  std::uniform_real_distribution<double> U(-1, 1);
  mf::MatrixXdR P(n, 3);
  for (int i = 0; i < n; ++i) {
    const double a = 3 * U(rng), b = 2 * U(rng);
    P.row(i) << a, b, 0.5 * std::sin(a) + (a > 0 ? 0.3 : 0.0) + noise * N(rng);
  }
  return P;
}

}  // namespace mf_test
