// The rule of docs/denoising_auto.md. It was measured on the tuning cases named there (synthetic
// noise along the normals on fandisk, and three third-party pairs) and checked on held-out ones.
// At the paper's operating point (Gaussian noise 0.15 h in random directions, which reads about
// 0.09) every value equals the old fixed default, so Table 2 of the paper is unchanged.
#include "auto_params.h"

#include <algorithm>
#include <stdexcept>

namespace mf {
namespace {

// Isolated spikes (noise_estimate.h): 0.011 and more on every impulsive case measured, at most
// 0.005 on Gaussian noise (random or normal directions, 0.1-0.7 h) and on clean CAD meshes.
bool impulsive(const NoiseEstimate& e) { return e.spike_fraction > 0.007; }

// Fidelity of the w-HO and TV normal filters: inversely proportional to the level (more noise, less
// trust in the input normals), between 3 and the old default 10.
double fidelity(double level) { return std::clamp(1.2 / level, 3.0, 10.0); }

}  // namespace

double auto_level(const NoiseEstimate& e) { return impulsive(e) ? std::max(e.noise, e.noise_rms) : e.noise; }

std::vector<AutoValue> auto_params(const std::string& filter, const NoiseEstimate& e) {
  const double level = auto_level(e);
  const bool strong = level >= 0.2;
  // Dynamic weights exp(-|difference|^4) read impulsive noise and noise from 0.13 on as features
  // and keep it (faces flipped by the noise stay flipped). 0.13: between fandisk's readings at
  // 0.2 h (0.108, weights better) and 0.3 h (0.153, weights worse) in random directions.
  const double dynamic = (impulsive(e) || level >= 0.13) ? 0.0 : 1.0;
  // Unfolding the targets of the folding-free update (normal_unfolding.h) from 0.1 on: between the
  // paper's operating point (0.15 h in random directions reads 0.080-0.096, where Table 2 stays as
  // it was) and 0.2 h (0.108-0.119 on four of the five benchmark meshes, joint 0.099), where it
  // leaves fewer foldovers (revision 6). Not below: there what looks folded in the filtered normals
  // is more and more the shape's own (thin parts of a scan: the Stanford dragon, reading 0.028,
  // unfolded 408 targets and came out with 414 faces against their neighbours instead of 397).
  const AutoValue unfold{"unfold_normals", level >= 0.1 ? 1.0 : 0.0};
  // w-HO's ALM at strong noise: 300 iterations instead of 100 (revision 7). There it never reaches
  // eps (the change per iteration stays at 5e-3 - 1e-1) and keeps sharpening: 300 were better on
  // 21 of the 26 benchmark cases reading 0.2 or more (block-noisy 4.51 -> 4.26 degrees, twelve 4.30
  // -> 3.97, fandisk impulsive 4.32 -> 3.92), worse by at most 0.5 % on the other five. Below 0.2
  // the ALM converges within 50-100 iterations (docs/benchmarks_alm_iterations.md).
  const AutoValue iterations{"max_iterations", strong ? 300.0 : 100.0};
  if (filter == "apply_normal_high_order_filtering")
    return {{"alpha", fidelity(level)}, {"r_p", strong ? 1.0 : 3.0}, {"dynamic_weights", dynamic}, iterations};
  if (filter == "apply_coord_high_order_normal_denoising")
    return {{"alpha", fidelity(level)}, {"r_p", strong ? 1.0 : 3.0}, {"dynamic_weights", dynamic}, iterations,
            unfold};
  if (filter == "apply_coord_laplacian_normal_denoising")  // smooths more per unit alpha: 0.9 / level
    return {{"alpha", std::clamp(0.9 / level, 1.0, 10.0)}, unfold};
  if (filter == "apply_coord_tv_normal_denoising")
    return {{"alpha", fidelity(level)}, {"r_p", strong ? 1.0 : 3.0}, unfold};
  if (filter == "apply_coord_bilateral_normal_denoising") {
    const bool high = level >= 0.35;  // wider range kernel, fewer iterations (they fold faces)
    return {{"sigma_r", high ? 0.6 : 0.35}, {"normal_iterations", high ? 5.0 : 20.0}, unfold};
  }
  // l0: lambda (units of h^2) weighs the count of non-flat edges against squared displacements,
  // so it grows with the noise variance: 2 level^2 (the paper's own automatic lambda, 0.02 x the
  // mean dihedral angle, was 1.5 to 4 times worse at 0.3).
  if (filter == "apply_coord_l0_denoising") return {{"lambda", std::max(2 * level * level, 0.005)}, unfold};
  return {};
}

std::vector<std::string> auto_param_names(const std::string& filter) {
  NoiseEstimate probe;
  std::vector<std::string> names;
  for (const auto& [name, value] : auto_params(filter, probe)) names.push_back(name);
  return names;
}

}  // namespace mf
