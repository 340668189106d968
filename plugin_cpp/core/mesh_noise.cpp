#include "mesh_noise.h"

#include <cmath>
#include <random>

#include "common.h"
#include "triangle_mesh.h"

namespace mf {
namespace {
// Uniform in (0, 1) from 53 random bits.
double uniform01(std::mt19937_64& rng) { return ((rng() >> 11) + 0.5) * (1.0 / 9007199254740992.0); }

// Two independent standard normal deviates (Box-Muller).
void normal_pair(std::mt19937_64& rng, double* a, double* b) {
  const double u = uniform01(rng), v = uniform01(rng);
  const double r = std::sqrt(-2.0 * std::log(u)), t = 2.0 * M_PI * v;
  *a = r * std::cos(t);
  *b = r * std::sin(t);
}
}  // namespace

void NoiseOptions::validate() const {
  require_in(kSigma, sigma, "gaussian noise: sigma (times the mean edge length)");
  require_in(kSeed, static_cast<double>(seed), "gaussian noise: seed");
}

MatrixXdR add_gaussian_noise(const MatrixXdR& V, const MatrixX3iR& F, const NoiseOptions& opt) {
  opt.validate();
  require(V.rows() > 0 && V.cols() == 3, "gaussian noise: V must be a non-empty #V by 3 matrix");
  require(V.allFinite(), "gaussian noise: V contains NaN or infinite coordinates");
  require(F.rows() > 0, "gaussian noise: the mesh has no faces (the noise scale is the mean edge length)");
  require((F.array() >= 0).all() && (F.array() < V.rows()).all(), "gaussian noise: face indices out of range");
  // The mean edge length, on an exact power-of-two rescaling when squared lengths would
  // underflow or overflow (coordinates near 1e-160 or 1e200).
  const int ex = coordinate_rescale_exponent(V);
  const MatrixXdR Vs = times_pow2(V, -ex);
  bool any_edge = false;
  for (Eigen::Index f = 0; f < F.rows() && !any_edge; ++f)
    for (int k = 0; k < 3; ++k) any_edge |= Vs.row(F(f, k)) != Vs.row(F(f, (k + 1) % 3));
  require(any_edge, "gaussian noise: every edge of the mesh has zero length (its vertices coincide), and the noise "
                    "is a multiple of the mean edge length: there is nothing to scale it by");
  const double h = std::ldexp(mean_edge_length(Vs, F), ex);
  std::mt19937_64 rng(opt.seed);
  MatrixXdR out = V;
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    Eigen::Vector3d d;
    double x, y, z, g;
    do {
      normal_pair(rng, &x, &y);
      normal_pair(rng, &z, &g);
      d = Eigen::Vector3d(x, y, z);
    } while (!(d.norm() > 1e-12));
    out.row(i) += (opt.sigma * h * g / d.norm()) * d.transpose();
  }
  require(out.allFinite(), "gaussian noise: the noisy coordinates overflow the largest double (1.8e308), as the "
                           "mesh's coordinates are close to it; scale the mesh down (e.g. by 2^-16) first");
  return out;
}

}  // namespace mf
