// The automatic-parameter rule: the old defaults at the paper's operating point, monotone in the
// level, impulsive noise detected, every denoiser covered.
#include <gtest/gtest.h>

#include <map>

#include "auto_params.h"
#include "mesh_fixtures.h"
#include "mesh_noise.h"

using namespace mf;

namespace {
std::map<std::string, double> as_map(const std::vector<AutoValue>& v) { return {v.begin(), v.end()}; }
NoiseEstimate level(double noise, double rms = -1, double spikes = 0.001) {
  NoiseEstimate e;
  e.noise = noise;
  e.noise_rms = rms < 0 ? noise : rms;
  e.spike_fraction = spikes;
  return e;
}
const char* kWho = "apply_coord_high_order_normal_denoising";
}  // namespace

TEST(AutoParams, OldDefaultsAtThePapersNoise) {
  // Gaussian noise of 0.15 h in random directions (Table 2) on a torus: the old fixed defaults.
  const auto t = mf_test::torus(120, 48);
  NoiseOptions o;
  o.sigma = 0.15;
  o.seed = 2;
  const NoiseEstimate e = estimate_noise(add_gaussian_noise(t.V, t.F, o), t.F);
  const auto who = as_map(auto_params(kWho, e));
  EXPECT_EQ(who.at("alpha"), 10.0);
  EXPECT_EQ(who.at("r_p"), 3.0);
  EXPECT_EQ(who.at("dynamic_weights"), 1.0);
  EXPECT_EQ(who.at("unfold_normals"), 0.0);
  EXPECT_EQ(who.at("max_iterations"), 100.0);
  const auto lap = as_map(auto_params("apply_coord_laplacian_normal_denoising", e));
  EXPECT_EQ(lap.at("alpha"), 10.0);
  EXPECT_EQ(lap.at("unfold_normals"), 0.0);
  const auto bil = as_map(auto_params("apply_coord_bilateral_normal_denoising", e));
  EXPECT_EQ(bil.at("sigma_r"), 0.35);
  EXPECT_EQ(bil.at("normal_iterations"), 20.0);
}

TEST(AutoParams, FidelityFallsWithTheLevel) {
  double last = 1e9;
  for (double s : {0.01, 0.1, 0.2, 0.3, 0.5, 1.0, 3.0}) {
    const double a = as_map(auto_params(kWho, level(s))).at("alpha");
    EXPECT_LE(a, last) << s;
    EXPECT_GE(a, 3.0);
    EXPECT_LE(a, 10.0);
    last = a;
  }
  // No dynamic weights from 0.13 on; strong noise (0.2 and more): first-order regulariser too.
  EXPECT_EQ(as_map(auto_params(kWho, level(0.129))).at("dynamic_weights"), 1.0);
  EXPECT_EQ(as_map(auto_params(kWho, level(0.13))).at("dynamic_weights"), 0.0);
  // Unfolding the update's targets from 0.1 on (the paper's operating point reads 0.080-0.096).
  EXPECT_EQ(as_map(auto_params(kWho, level(0.099))).at("unfold_normals"), 0.0);
  EXPECT_EQ(as_map(auto_params(kWho, level(0.1))).at("unfold_normals"), 1.0);
  EXPECT_EQ(as_map(auto_params("apply_normal_high_order_filtering", level(0.3))).count("unfold_normals"), 0u);
  EXPECT_EQ(as_map(auto_params(kWho, level(0.19))).at("dynamic_weights"), 0.0);
  EXPECT_EQ(as_map(auto_params(kWho, level(0.19))).at("r_p"), 3.0);
  EXPECT_EQ(as_map(auto_params(kWho, level(0.2))).at("dynamic_weights"), 0.0);
  EXPECT_EQ(as_map(auto_params(kWho, level(0.2))).at("r_p"), 1.0);
  // The ALM runs 300 iterations at strong noise, where it does not reach eps (revision 7).
  EXPECT_EQ(as_map(auto_params(kWho, level(0.19))).at("max_iterations"), 100.0);
  EXPECT_EQ(as_map(auto_params(kWho, level(0.2))).at("max_iterations"), 300.0);
  EXPECT_EQ(as_map(auto_params("apply_normal_high_order_filtering", level(0.2))).at("max_iterations"), 300.0);
  EXPECT_EQ(as_map(auto_params("apply_coord_tv_normal_denoising", level(0.3))).count("max_iterations"), 0u);
}

TEST(AutoParams, ImpulsesRaiseTheLevelAndDropTheDynamicWeights) {
  // Weak background noise with isolated spikes: the RMS level, no dynamic weights.
  const NoiseEstimate imp = level(0.07, 0.3, 0.02);
  EXPECT_DOUBLE_EQ(auto_level(imp), 0.3);
  EXPECT_EQ(as_map(auto_params(kWho, imp)).at("dynamic_weights"), 0.0);
  // A high RMS from sharp edges (their residuals are not isolated) is not impulsive.
  const NoiseEstimate edges = level(0.1, 0.16, 0.004);
  EXPECT_DOUBLE_EQ(auto_level(edges), 0.1);
  EXPECT_EQ(as_map(auto_params(kWho, edges)).at("dynamic_weights"), 1.0);
}

TEST(AutoParams, EveryDenoiserAndItsNames) {
  for (const char* f : {kWho, "apply_normal_high_order_filtering", "apply_coord_laplacian_normal_denoising",
                        "apply_coord_tv_normal_denoising", "apply_coord_bilateral_normal_denoising",
                        "apply_coord_l0_denoising"}) {
    const auto names = auto_param_names(f);
    EXPECT_FALSE(names.empty()) << f;
    EXPECT_EQ(names.size(), auto_params(f, level(0.3)).size()) << f;
  }
  EXPECT_TRUE(auto_params("compute_denoising_error", level(0.3)).empty());
}
