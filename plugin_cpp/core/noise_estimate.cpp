// Umbrella-residual noise estimation. For an interior vertex i with one-ring neighbours j (k of
// them), r_i = n_i . (v_i - mean_j v_j), n_i the sum of the one-ring's face cross products
// normalised. That sum does not depend on v_i (for a closed ring it is sum_j v_j x v_j+1), so
// r_i is linear in the noise: with independent noise of std s along the normal, var r_i =
// s^2 (1 + 1/k) on a plane. sigma = 1.4826 median |r_i| / sqrt(1 + 1/k_i) (the MAD scale of
// Donoho and Johnstone), robust to the minority of residuals that sharp features and impulses
// make. Two corrections measured on synthetic noise (docs/noise_estimation.md): the residual
// shrinks at high noise as the ring's normal tilts (x (1 + 0.46 s^2), s = sigma / h); and noise
// lengthens the edges, h^2 ~ h0^2 + 1.75 sigma^2 for noise along the normal.
#include "noise_estimate.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "triangle_mesh.h"

namespace mf {
namespace {

const char* kWho = "noise estimation: ";

void check_input(const MatrixXdR& V, const MatrixX3iR& F) {
  if (V.rows() == 0) throw std::invalid_argument(std::string(kWho) + "the mesh has no vertices");
  if (V.cols() != 3)
    throw std::invalid_argument(std::string(kWho) + "V must be #V by 3, got " + std::to_string(V.cols()) +
                                " columns");
  if (F.rows() == 0)
    throw std::invalid_argument(std::string(kWho) +
                                "the mesh has no faces (a point cloud); a triangle mesh is needed");
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    if (!V.row(v).allFinite())
      throw std::invalid_argument(std::string(kWho) + "vertex " + std::to_string(v) +
                                  " has a NaN or infinite coordinate");
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (F(f, k) < 0 || F(f, k) >= V.rows())
        throw std::invalid_argument(std::string(kWho) + "face " + std::to_string(f) + " has vertex index " +
                                    std::to_string(F(f, k)) + " outside [0, " + std::to_string(V.rows()) + ")");
}

double median(std::vector<double> x) {
  const size_t m = x.size() / 2;
  std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(m), x.end());
  double med = x[m];
  if (x.size() % 2 == 0) med = 0.5 * (med + *std::max_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(m)));
  return med;
}

// Isolated spikes: a spike of height g at v_i gives r_i ~ g but only ~g/k at its neighbours,
// while a sharp edge or a corner region raises its neighbours' residuals alike. So a residual
// above max(4 sigma, 0.1 h) and above twice every ring neighbour's counts as a spike. `edges`
// holds the sorted undirected edges (key a << 32 | b, repeated per face), `all` every vertex's
// residual, `used` the vertices measured, s0 the robust sigma.
double spike_fraction(const std::vector<uint64_t>& edges, Eigen::Index n,
                      const std::vector<double>& all, const std::vector<Eigen::Index>& used, double s0) {
  std::vector<double> ring_max(static_cast<size_t>(n), 0.0);
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    const size_t a = static_cast<size_t>(edges[i] >> 32), b = static_cast<size_t>(edges[i] & 0xffffffffu);
    ring_max[a] = std::max(ring_max[a], all[b]), ring_max[b] = std::max(ring_max[b], all[a]);
    i = j;
  }
  const double spike = std::max(4 * s0, 0.1);
  double spikes = 0;
  for (Eigen::Index i : used) {
    const double x = all[static_cast<size_t>(i)];
    spikes += (x > spike && x > 2 * ring_max[static_cast<size_t>(i)]) ? 1 : 0;
  }
  return spikes / static_cast<double>(used.size());
}

}  // namespace

NoiseEstimate estimate_noise(const MatrixXdR& V_in, const MatrixX3iR& F) {
  check_input(V_in, F);
  double h = 1;
  const MatrixXdR V = normalised_vertices(V_in, F, &h);  // unit mean edge: no over/underflow
  const Eigen::Index n = V.rows();

  // Undirected edges (a < b), once per face that uses them; faces repeating a vertex are skipped.
  std::vector<uint64_t> half;  // key a << 32 | b, once per face using the edge
  half.reserve(static_cast<size_t>(3 * F.rows()));
  Eigen::MatrixX3d vn = Eigen::MatrixX3d::Zero(n, 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
    if (a == b || b == c || a == c) continue;
    const Eigen::RowVector3d ab = V.row(b) - V.row(a), ac = V.row(c) - V.row(a);
    const Eigen::RowVector3d cr = ab.cross(ac);
    for (int k = 0; k < 3; ++k) {
      vn.row(F(f, k)) += cr;
      const long long u = std::min(F(f, k), F(f, (k + 1) % 3)), w = std::max(F(f, k), F(f, (k + 1) % 3));
      half.push_back(static_cast<uint64_t>(u) << 32 | static_cast<uint64_t>(w));
    }
  }
  {
    const std::vector<uint32_t> order = order_by_edge_key(half);
    std::vector<uint64_t> sorted(half.size());
    for (size_t i = 0; i < half.size(); ++i) sorted[i] = half[order[i]];
    half.swap(sorted);
  }
  std::vector<int> k(static_cast<size_t>(n), 0);
  std::vector<char> excluded(static_cast<size_t>(n), 0);  // on a boundary or non-manifold edge
  Eigen::MatrixX3d sum = Eigen::MatrixX3d::Zero(n, 3);
  for (size_t i = 0; i < half.size();) {
    size_t j = i;
    while (j < half.size() && half[j] == half[i]) ++j;
    const Eigen::Index a = static_cast<Eigen::Index>(half[i] >> 32), b = static_cast<Eigen::Index>(half[i] & 0xffffffffu);
    if (j - i != 2) excluded[static_cast<size_t>(a)] = excluded[static_cast<size_t>(b)] = 1;
    ++k[static_cast<size_t>(a)], ++k[static_cast<size_t>(b)];
    sum.row(a) += V.row(b), sum.row(b) += V.row(a);
    i = j;
  }

  std::vector<double> r;  // |residual| / sqrt(1 + 1/k) of the vertices used
  std::vector<double> all(static_cast<size_t>(n), 0.0);  // the same for every vertex with a normal
  std::vector<Eigen::Index> used;
  r.reserve(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    const int ki = k[static_cast<size_t>(i)];
    const double len = vn.row(i).norm();
    if (ki == 0 || !(len > 0)) continue;
    const double res = (V.row(i) - sum.row(i) / ki).dot(vn.row(i) / len);
    all[static_cast<size_t>(i)] = std::abs(res) / std::sqrt(1.0 + 1.0 / ki);
    if (ki < 3 || excluded[static_cast<size_t>(i)]) continue;
    r.push_back(all[static_cast<size_t>(i)]);
    used.push_back(i);
  }
  if (r.empty())
    throw std::invalid_argument(std::string(kWho) +
                                "no vertex has a closed ring of at least 3 neighbours, so there is nothing to "
                                "measure the noise on (the mesh is all boundary)");

  NoiseEstimate e;
  e.vertices_used = static_cast<int>(r.size());
  const double s0 = 1.4826 * median(r);  // in units of the input's mean edge
  const double s = s0 * (1 + 0.46 * s0 * s0);
  double ss = 0, outliers = 0;
  for (double x : r) ss += x * x, outliers += x > 3 * s0 ? 1 : 0;
  const double rms = std::sqrt(ss / static_cast<double>(r.size()));
  const double h0 = std::sqrt(std::max(1 - 1.75 * s * s, 0.25));  // clean mean edge / input's
  e.noise = s / h0;
  e.noise_rms = rms / h0;
  e.outlier_fraction = outliers / static_cast<double>(r.size());
  e.spike_fraction = spike_fraction(half, n, all, used, s0);
  e.sigma = s * h;
  e.mean_edge = h;
  e.clean_mean_edge = h0 * h;
  return e;
}

}  // namespace mf
