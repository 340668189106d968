// The denoising filters (Liu, Lai, Zhang, Wu: high-order normal filtering with dynamic weights, and
// the baselines TV, bilateral, l0), the noise of the paper's experiments and its error metrics.
// Defaults come from the Options structs, so they are declared once.
#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>

#include "bilateral_normal_filtering.h"
#include "l0_denoising.h"
#include "memory_guard.h"
#include "mesh_denoise.h"
#include "mesh_metrics.h"
#include "mesh_noise.h"
#include "high_order_normal_filtering.h"
#include "laplacian_normal_filtering.h"
#include "tv_normal_filtering.h"
#include "registry.h"
#include "triangle_mesh.h"
#include "vertex_update.h"

namespace mf {
namespace {

// Options structs with reweighting (w-HO, l1-Laplacian) have a dynamic_weights switch; TV has none.
template <class O, class = void>
struct has_dynamic_weights : std::false_type {};
template <class O>
struct has_dynamic_weights<O, std::void_t<decltype(O::dynamic_weights)>> : std::true_type {};

const char* kPaper =
    " (Liu, Lai, Zhang, Wu, \"Triangulated surface denoising using high order regularization with "
    "dynamic weights\").";

template <class O>
std::vector<ParamSpec> filter_params(const O& d, const char* model) {
  std::vector<ParamSpec> ps = {
      {"alpha", "Fidelity (alpha)", ParamType::Float, d.alpha, O::kAlpha.min, O::kAlpha.max, {},
       std::string("Weight of the fidelity term alpha/2 |N - N_in|^2 of ") + model +
           ". Larger keeps more of the input (less smoothing), smaller smooths more. Lengths are "
           "divided by the mean edge length first, so alpha does not depend on the mesh's scale."},
      {"r_p", "Penalty (r_p)", ParamType::Float, d.r_p, O::kRp.min, O::kRp.max, {},
       "Penalty of the augmented Lagrangian method (Algorithm 1). Too small leaves noise, too "
       "large over-smooths; dimensionless."},
      {"max_iterations", "Max iterations (K)", ParamType::Int, static_cast<double>(d.max_iterations),
       O::kMaxIterations.min, O::kMaxIterations.max, {}, "Outer iterations of Algorithm 1 at most."},
      {"eps", "Stop tolerance (eps)", ParamType::Float, d.eps, O::kEps.min, O::kEps.max, {},
       "Stop when the area-weighted RMS change of the normals between two iterations, "
       "|N^k - N^(k-1)| / |N^k|, is below eps."},
      {"cg_iterations", "CG iterations", ParamType::Int, static_cast<double>(d.cg_iterations), O::kCgIterations.min,
       O::kCgIterations.max, {},
       "Conjugate-gradient iterations per N-subproblem (26)."},
  };
  if constexpr (has_dynamic_weights<O>::value)
    ps.insert(ps.begin() + 2,
              {"dynamic_weights", "Dynamic weights", ParamType::Bool, d.dynamic_weights ? 1.0 : 0.0, 0, 1, {},
               "Reweight every term by exp(-|difference|^4) of the current normals, updated at every "
               "iteration (sharper edges); off: all weights 1."});
  return ps;
}

std::vector<ParamSpec> update_params(const VertexUpdateOptions& d) {
  return {
      {"vertex_update", "Vertex update", ParamType::Enum, static_cast<double>(d.method), 0, 1,
       {"folding_free", "orthogonality"},
       "folding_free: the paper's update (30), minimised by L-BFGS, which keeps faces facing their "
       "normals; orthogonality: the classic update (29) of Sun et al. by gradient descent, which can "
       "fold faces at high noise."},
      {"eta", "Vertex fidelity (eta)", ParamType::Float, d.eta, d.kEta.min, d.kEta.max, {},
       "Weight of eta/2 |v - v_in|^2 in the folding-free update (30); dimensionless (coordinates "
       "are divided by the mean edge length). Smaller follows the filtered normals more closely."},
      {"vertex_iterations", "Vertex iterations", ParamType::Int, static_cast<double>(d.iterations),
       d.kIterations.min, d.kIterations.max, {}, "L-BFGS iterations (folding_free) or gradient-descent steps (orthogonality) at most."},
      {"unfold_normals", "Unfold normals", ParamType::Bool, d.unfold ? 1.0 : 0.0, 0, 1, {},
       "Before the folding-free update, turn back the filtered normals that point against (more than 90 degrees "
       "from) the area-weighted sum of the normals around them (faces the noise turned over and the filter kept), round by "
       "round. Off: the update follows the filtered normals as they are. The orthogonality update does not use it."},
  };
}

/// The fields every denoising filter shares: a filter of a triangle mesh that changes it, run by
/// the numpy function `function` (with `method`).
FilterSpec mesh_filter(const char* name, const char* display, const char* function, const char* method = "",
                       const char* category = "Smoothing, Fairing and Deformation", const char* kind = "apply") {
  FilterSpec f;
  f.name = name;
  f.display = display;
  f.category = category;
  f.kind = kind;
  f.needs_faces = true;
  f.python_function = function;
  f.python_method = method;
  return f;
}

/// The outputs of the normal filtering and vertex update (DenoiseResult). `moves`: V are the
/// input layer's new vertices (else the input's, unchanged, and the face normals are set).
std::vector<OutputSpec> denoise_outputs(bool moves) {
  using T = OutputType;
  using R = OutputRole;
  return {
      {"V", T::Matrix, moves ? R::Vertices : R::Value,
       moves ? "#V by 3: the denoised vertices (F is unchanged)" : "#V by 3: the input's vertices, unchanged"},
      {"normals", T::Matrix, moves ? R::Value : R::FaceNormals, "#F by 3: the filtered unit face normals"},
      {"iterations", T::Int, R::Value, "iterations of the normal filter run"},
      {"converged", T::Bool, R::Value, "true when the change fell below eps (else max_iterations stopped it)"},
      {"final_energy", T::Float, R::Value, "the last entry of energy"},
      {"energy", T::FloatArray, R::Value,
       "the model's energy after each iteration (normalised units: lengths over the mean edge length)"},
      {"change", T::FloatArray, R::Value, "|N^k - N^(k-1)| / |N^k| per iteration"},
      {"scale", T::Float, R::Value, "the mean edge length the coordinates were divided by"},
      {"flipped_vs_filtered", T::Int, R::Value,
       "faces of V whose normal is more than 90 degrees from the filtered normal they were moved towards (after "
       "unfold_normals, if it ran; -1: no vertex update was run); compute_denoising_error's foldovers compares with the clean reference instead"},
      {"vertex_iterations", T::Int, R::Value, "iterations of the vertex update run (0: none)"},
      {"normals_unfolded", T::Int, R::Value, "filtered normals turned back before the vertex update (unfold_normals)"},
      {"vertex_energy", T::FloatArray, R::Value, "energy of the vertex update, initial then per iteration"},
      {"seconds", T::Float, R::Value, "wall-clock time of the filter and the update"},
      {"seconds_filter", T::Float, R::Value, "wall-clock time of the normal filtering"},
      {"seconds_update", T::Float, R::Value, "wall-clock time of the vertex update"},
  };
}

}  // namespace

FilterResult vertex_update_result(MatrixXdR&& V, VertexUpdateResult&& u) {
  FilterResult out;
  out["V"] = std::move(V);
  out["flipped_vs_filtered"] = static_cast<long long>(u.foldovers);
  out["vertex_iterations"] = static_cast<long long>(u.iterations);
  out["normals_unfolded"] = static_cast<long long>(u.unfolded);
  out["vertex_energy"] = std::move(u.energy);
  return out;
}

namespace {

FilterResult denoise_result(MatrixXdR&& V, NormalFilterResult&& f, VertexUpdateResult&& u, double seconds_filter,
                            double seconds_update) {
  FilterResult out = vertex_update_result(std::move(V), std::move(u));
  out["normals"] = MatrixXdR(std::move(f.normals));
  out["iterations"] = static_cast<long long>(f.iterations);
  out["converged"] = f.converged;
  out["final_energy"] = f.energy.empty() ? 0.0 : f.energy.back();
  out["energy"] = std::move(f.energy);
  out["change"] = std::move(f.change);
  out["scale"] = f.scale;
  out["seconds"] = seconds_filter + seconds_update;
  out["seconds_filter"] = seconds_filter;
  out["seconds_update"] = seconds_update;
  return out;
}

HighOrderOptions high_order_options(const ParamValues& v);
LaplacianOptions laplacian_options(const ParamValues& v);
TvOptions tv_options(const ParamValues& v);
BilateralOptions bilateral_options(const ParamValues& v);
L0DenoiseOptions l0_options(const ParamValues& v);
VertexUpdateOptions vertex_update_options(const ParamValues& v, int threads);
NoiseOptions noise_options(const ParamValues& v);

const char* kSimplify = "simplify the mesh first (pymeshlab: meshing_decimation_quadric_edge_collapse)";

using DenoiseFn = std::function<DenoiseResult(const MatrixXdR&, const MatrixX3iR&, const ParamValues&, int, Progress*)>;

// A two-stage denoiser as a run: the memory check, then the filter on an exact power-of-two
// rescaling of coordinates at 1e-160 or 1e200 (rescale_exponent).
std::function<FilterResult(const FilterInputs&, const ParamValues&)> denoiser(const char* name, bool factorises,
                                                                               DenoiseFn run) {
  return [name = std::string(name), factorises, run](const FilterInputs& in, const ParamValues& v) {
    require_memory(denoise_memory_estimate(in.V().rows(), in.F().rows(), factorises), name, kSimplify);
    DenoiseResult r = on_rescaled(
        in.V(), [&](const MatrixXdR& V) { return run(V, in.F(), v, in.threads, in.progress); },
        [&name](DenoiseResult& d, int e) {
          d.V = times_pow2(d.V, e);
          d.filter.scale = std::ldexp(d.filter.scale, e);
          // Coordinates within a few per cent of the largest double leave no room to move.
          if (!d.V.allFinite())
            throw Error(name + ": the result does not fit in double precision: a vertex moved past the largest "
                               "double (1.8e308), as the mesh's coordinates are close to it; scale the mesh down "
                               "(e.g. by 2^-16) and denoise again");
        });
    if (in.progress) in.progress->report(100, "done", true);
    return denoise_result(std::move(r.V), std::move(r.filter), std::move(r.update), r.seconds_filter,
                          r.seconds_update);
  };
}

// The two-stage denoisers: their options from the values, then normal filtering and the vertex update.
template <class O>
DenoiseFn two_stage(O (*options)(const ParamValues&),
                    DenoiseResult (*solve)(const MatrixXdR&, const MatrixX3iR&, const O&, const VertexUpdateOptions&,
                                           Progress*)) {
  return [options, solve](const MatrixXdR& V, const MatrixX3iR& F, const ParamValues& v, int threads, Progress* p) {
    O o = options(v);
    o.threads = threads;
    return solve(V, F, o, vertex_update_options(v, threads), p);
  };
}

DenoiseResult run_l0(const MatrixXdR& V, const MatrixX3iR& F, const ParamValues& v, int threads, Progress* p) {
  L0DenoiseOptions o = l0_options(v);
  o.threads = threads;
  const VertexUpdateOptions u = vertex_update_options(v, threads);  // optional for l0: its own result is final
  return denoise_l0(V, F, o, v.at("folding_free_update") != 0 ? &u : nullptr, p);
}

FilterResult run_normals_only(const FilterInputs& in, const ParamValues& v) {
  HighOrderOptions o = high_order_options(v);
  o.threads = in.threads;
  const auto t0 = std::chrono::steady_clock::now();
  NormalFilterResult f = high_order_normal_filtering(in.V(), in.F(), o, in.progress);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  VertexUpdateResult none;
  none.foldovers = -1;  // no vertex update was run
  return denoise_result(MatrixXdR(in.V()), std::move(f), std::move(none), seconds, 0.0);
}

/// Filter::validate of a filter whose options come from `options` (and, with `update`, the
/// vertex update's).
template <class O>
std::function<void(const ParamValues&)> validator(O (*options)(const ParamValues&), bool update) {
  return [options, update](const ParamValues& v) {
    options(v).validate();
    if (update) vertex_update_options(v, 0).validate();
  };
}

FilterResult run_noise(const FilterInputs& in, const ParamValues& v) {
  FilterResult out;
  out["V"] = add_gaussian_noise(in.V(), in.F(), noise_options(v));
  return out;
}

FilterResult run_error(const FilterInputs& in, const ParamValues&) {
  const MeshRef& ref = in.meshes.at("reference_mesh");
  const DenoisingError e = denoising_error(in.V(), in.F(), *ref.V, *ref.F);
  FilterResult out;
  out["msae"] = e.msae;
  out["mean_angle_deg"] = e.mean_angle_deg;
  out["ev2"] = e.ev2;
  out["ev2_relative"] = e.ev2_relative;
  out["foldovers"] = static_cast<long long>(e.foldovers);
  out["d_global"] = e.d_global;
  out["d_local"] = e.d_local;
  return out;
}

}  // namespace

// Long: the declaration table of the six denoisers (one entry each, parameters listed once), not logic.
std::vector<Filter> denoise_filters() {
  const HighOrderOptions ho{};
  const LaplacianOptions lap{};
  const TvOptions tv{};
  const VertexUpdateOptions vu{};
  // Sun et al.'s update, as the TV paper [64] uses it.
  const VertexUpdateOptions vu_own{VertexUpdateMethod::Orthogonality, vu.eta, 20};
  const NoiseOptions noise{};
  std::vector<Filter> out;

  FilterSpec who = mesh_filter("apply_coord_high_order_normal_denoising", "High-Order Normal Denoising (w-HO)",
                               "denoise", "high_order");
  who.description =
      std::string("Denoises a triangle mesh in two stages: the face normals are filtered by second-order "
                  "regularisation with dynamic weights (model (20), augmented Lagrangian Algorithm 1), then the "
                  "vertices are moved to match them (folding-free update (30) or Sun et al.'s (29)). Keeps "
                  "sharp edges and smooth regions without staircases") + kPaper;
  who.params = filter_params(ho, "model (20)");
  for (auto& p : update_params(vu)) who.params.push_back(p);
  who.outputs = denoise_outputs(true);
  who.python_result = "DenoiseResult";
  who.cli_command = "denoise";
  out.push_back({who, denoiser(who.name.c_str(), false, two_stage(high_order_options, denoise_high_order)), {},
                 validator(high_order_options, true)});

  FilterSpec nho = who;
  nho.name = "apply_normal_high_order_filtering";
  nho.display = "High-Order Face Normal Filtering";
  nho.python_method = "normals_only";
  nho.outputs = denoise_outputs(false);
  nho.description = std::string("Filters the face normals only (model (20), Algorithm 1) and stores them as the "
                                "mesh's face normals; the vertices do not move") + kPaper;
  nho.params = filter_params(ho, "model (20)");
  out.push_back({nho, run_normals_only, {}, validator(high_order_options, false)});

  FilterSpec lp = mesh_filter("apply_coord_laplacian_normal_denoising", "l1-Laplacian Normal Denoising", "denoise",
                              "laplacian");
  lp.description = std::string("The paper's comparison model (32): face normals filtered by an l1 penalty on their "
                               "piecewise-constant Laplacian with dynamic weights, solved like Algorithm 1, then the "
                               "vertex update. Blurs sharp edges more than the high-order filter") + kPaper;
  lp.params = filter_params(lap, "model (32)");
  for (auto& p : update_params(vu)) lp.params.push_back(p);
  lp.outputs = who.outputs;
  lp.python_result = who.python_result;
  lp.cli_command = who.cli_command;
  out.push_back({lp, denoiser(lp.name.c_str(), false, two_stage(laplacian_options, denoise_laplacian)), {},
                 validator(laplacian_options, true)});

  FilterSpec tvs = mesh_filter("apply_coord_tv_normal_denoising", "TV Normal Denoising", "denoise", "tv");
  tvs.description =
      "Total-variation normal filtering (Zhang, Wu, Zhang, Deng, \"Variational mesh denoising using total "
      "variation and piecewise constant function space\", IEEE TVCG 2015): the face normals minimise the "
      "edge-length-weighted norms of their jumps across edges plus a fidelity term, on the unit sphere, by the "
      "augmented Lagrangian method; then the vertex update (Sun et al.'s, as in that paper, by default). Keeps flat "
      "regions and sharp edges; smooth curved regions come out piecewise flat (staircase).";
  tvs.params = filter_params(tv, "the TV model");
  for (auto& p : update_params(vu_own)) tvs.params.push_back(p);
  tvs.outputs = who.outputs;
  tvs.python_result = who.python_result;
  tvs.cli_command = who.cli_command;
  out.push_back({tvs, denoiser(tvs.name.c_str(), false, two_stage(tv_options, denoise_tv)), {},
                 validator(tv_options, true)});

  const BilateralOptions bil{};
  FilterSpec bl = mesh_filter("apply_coord_bilateral_normal_denoising", "Bilateral Normal Denoising", "denoise",
                              "bilateral");
  bl.description =
      "Bilateral normal filtering (Zheng, Fu, Au, Tai, \"Bilateral normal filtering for mesh denoising\", IEEE "
      "TVCG 2011; \"bw-Laplacian\" in Liu et al.): each face normal becomes the average of its neighbours' "
      "normals weighted by area, a spatial Gaussian of the centroid distance and a range Gaussian of the normal "
      "difference, iterated (local scheme) or as one global quadratic problem; then the vertex update (Sun et al.'s, "
      "as in that paper, by default). Keeps smooth regions; rounds sharp edges more than TV or w-HO.";
  bl.params = {
      {"scheme", "Scheme", ParamType::Enum, static_cast<double>(bil.scheme), 0, 1, {"local", "global"},
       "local: the iterative filter; global: one sparse linear system with the weights of the input normals."},
      {"neighborhood", "Neighbourhood", ParamType::Enum, static_cast<double>(bil.neighborhood), 0, 1,
       {"edge", "vertex"}, "The faces averaged: those sharing an edge with the face, or sharing a vertex."},
      {"sigma_s", "Spatial sigma", ParamType::Float, bil.sigma_s, bil.kSigmaS.min, bil.kSigmaS.max, {},
       "Spatial Gaussian's sigma as a multiple of the mean distance between adjacent face centroids."},
      {"sigma_r", "Range sigma", ParamType::Float, bil.sigma_r, bil.kSigmaR.min, bil.kSigmaR.max, {},
       "Range Gaussian's sigma on |n_i - n_j| of unit normals; smaller keeps sharper edges."},
      {"normal_iterations", "Normal iterations", ParamType::Int, static_cast<double>(bil.iterations),
       bil.kIterations.min, bil.kIterations.max, {},
       "Iterations of the local scheme."},
      {"lambda", "Fidelity (lambda)", ParamType::Float, bil.lambda, bil.kLambda.min, bil.kLambda.max, {},
       "Global scheme: weight of the fidelity to the input normals, in (0, 1]; smaller smooths more."},
  };
  for (auto& p : update_params(vu_own)) bl.params.push_back(p);
  bl.outputs = who.outputs;
  bl.python_result = who.python_result;
  bl.cli_command = who.cli_command;
  out.push_back({bl, denoiser(bl.name.c_str(), false, two_stage(bilateral_options, denoise_bilateral)), {},
                 validator(bilateral_options, true)});

  const L0DenoiseOptions l0{};
  FilterSpec lz = mesh_filter("apply_coord_l0_denoising", "L0 Denoising", "denoise", "l0");
  lz.description =
      "Mesh denoising via l0 minimization (He and Schaefer, ACM TOG 2013): minimises |p - p_in|^2 + lambda |D p|_0 "
      "over the vertex positions p, D the area-based edge operator that vanishes where the two triangles of an edge "
      "are coplanar, by alternating a hard threshold per edge and a sparse linear solve while the penalty beta grows "
      "from beta_0 to beta_max by kappa. Gives flat regions and sharp edges; smooth curved regions come out faceted. "
      "Optionally its normals then drive the folding-free vertex update.";
  lz.params = {
      {"lambda", "Sparsity (lambda)", ParamType::Float, l0.lambda, l0.kLambda.min, l0.kLambda.max, {},
       "Weight of the number of non-flat edges, in units of the squared mean edge length; 0: the paper's automatic "
       "0.02 x the mean dihedral angle."},
      {"beta_0", "First penalty (beta_0)", ParamType::Float, l0.beta_0, l0.kBeta.min, l0.kBeta.max, {},
       "Start of the schedule (below beta_max)."},
      {"beta_max", "Last penalty (beta_max)", ParamType::Float, l0.beta_max, l0.kBeta.min, l0.kBeta.max, {},
       "The schedule runs while beta < beta_max."},
      {"kappa", "Penalty growth (kappa)", ParamType::Float, l0.kappa, l0.kKappa.min, l0.kKappa.max, {},
       "beta is multiplied by kappa at every step."},
      {"alpha_0", "Regularisation (alpha_0)", ParamType::Float, l0.alpha_0, l0.kAlpha0.min, l0.kAlpha0.max, {},
       "First weight of the regulariser R that keeps triangles from degenerating (halved every step); 0: the "
       "paper's automatic 0.1 x the mean dihedral angle."},
      {"regularize", "Regularise", ParamType::Bool, l0.regularize ? 1.0 : 0.0, 0, 1, {},
       "Use the regulariser R (off: alpha = 0 throughout)."},
      {"update_operator", "Update the operator", ParamType::Bool, l0.update_operator ? 1.0 : 0.0, 0, 1, {},
       "Rebuild D from the current vertices at every step (off: D of the input throughout)."},
      {"folding_free_update", "Folding-free update", ParamType::Bool, 0, 0, 1, {},
       "Afterwards move the input vertices to the l0 result's face normals with the folding-free update (30)."},
  };
  for (auto& p : update_params(vu))
    if (p.name != "vertex_update") lz.params.push_back(p);
  lz.outputs = who.outputs;
  lz.python_result = who.python_result;
  lz.cli_command = who.cli_command;
  out.push_back({lz, denoiser(lz.name.c_str(), true, run_l0), {}, validator(l0_options, true)});

  FilterSpec gn = mesh_filter("apply_coord_gaussian_noise", "Gaussian Noise in Random Directions", "add_noise");
  gn.description = "Moves every vertex by g d, d a uniformly random unit direction and g normal with standard "
                   "deviation noise x the mean edge length (the noise of the paper's experiments). Seeded: the "
                   "same seed gives the same mesh on every platform.";
  gn.params = {
      {"noise", "Noise (x mean edge)", ParamType::Float, noise.sigma, noise.kSigma.min, noise.kSigma.max, {},
       "Standard deviation as a multiple of the mean edge length (the paper uses 0.1 to 0.7)."},
      {"seed", "Seed", ParamType::Int, static_cast<double>(noise.seed), noise.kSeed.min, noise.kSeed.max, {},
       "Seed of the std::mt19937_64 generator."},
  };
  gn.outputs = {{"V", OutputType::Matrix, OutputRole::Vertices, "#V by 3: the noisy vertices (F is unchanged)"}};
  gn.python_result = "=V";
  gn.cli_command = "noise";
  out.push_back({gn, run_noise, {}, validator(noise_options, false)});

  FilterSpec err = mesh_filter("compute_denoising_error", "Denoising Error (MSAE, E_v,2)", "denoising_error", "",
                               "Quality Measure", "compute");
  err.description = "Compares a mesh with a reference (clean) mesh: MSAE (mean squared angle between face "
                    "normals, radians^2; same connectivity only), E_v,2 (area-weighted RMS distance from the "
                    "vertices to the reference surface, exact point-to-triangle), the foldover count (faces "
                    "turned by more than 90 degrees), and the triangle quality D_global, D_local.";
  err.params = {
      {"reference_mesh", "Reference (clean) mesh", ParamType::Mesh, -1, -1, 0, {},
       "The layer holding the clean mesh to compare the current one with."},
  };
  using T = OutputType;
  err.outputs = {
      {"msae", T::Float, OutputRole::Value,
       "mean squared angle between the face normals, radians^2 (-1 if the faces differ from the reference's)"},
      {"mean_angle_deg", T::Float, OutputRole::Value, "mean angle between the face normals, degrees (-1 if the faces differ)"},
      {"ev2", T::Float, OutputRole::Value, "E_v,2, absolute (the paper's vertex-based error of Sun et al.)"},
      {"ev2_relative", T::Float, OutputRole::Value, "ev2 over the reference's mean edge length"},
      {"foldovers", T::Int, OutputRole::Value,
       "faces turned by more than 90 degrees from the reference's (-1 if the faces differ); a denoising result's "
       "flipped_vs_filtered compares with the filtered normals instead"},
      {"d_global", T::Float, OutputRole::Value, "min face area / max face area"},
      {"d_local", T::Float, OutputRole::Value, "min over faces of shortest / longest edge"},
  };
  err.python_result = "dict";
  err.cli_command = "error";
  out.push_back({err, run_error, {}, {}});
  return out;
}

namespace {
template <class O>
O filter_options(const ParamValues& v) {
  O o;
  o.alpha = v.at("alpha");
  o.r_p = v.at("r_p");
  if constexpr (has_dynamic_weights<O>::value) o.dynamic_weights = v.at("dynamic_weights") != 0;
  o.max_iterations = static_cast<int>(v.at("max_iterations"));
  o.eps = v.at("eps");
  o.cg_iterations = static_cast<int>(v.at("cg_iterations"));
  return o;
}

HighOrderOptions high_order_options(const ParamValues& v) { return filter_options<HighOrderOptions>(v); }
LaplacianOptions laplacian_options(const ParamValues& v) { return filter_options<LaplacianOptions>(v); }
TvOptions tv_options(const ParamValues& v) { return filter_options<TvOptions>(v); }

BilateralOptions bilateral_options(const ParamValues& v) {
  BilateralOptions o;
  o.scheme = static_cast<int>(v.at("scheme")) == 1 ? BilateralScheme::Global : BilateralScheme::Local;
  o.neighborhood = static_cast<int>(v.at("neighborhood")) == 0 ? FaceNeighborhood::Edge : FaceNeighborhood::Vertex;
  o.sigma_s = v.at("sigma_s");
  o.sigma_r = v.at("sigma_r");
  o.iterations = static_cast<int>(v.at("normal_iterations"));
  o.lambda = v.at("lambda");
  return o;
}

L0DenoiseOptions l0_options(const ParamValues& v) {
  L0DenoiseOptions o;
  o.lambda = v.at("lambda");
  o.beta_0 = v.at("beta_0");
  o.beta_max = v.at("beta_max");
  o.kappa = v.at("kappa");
  o.alpha_0 = v.at("alpha_0");
  o.regularize = v.at("regularize") != 0;
  o.update_operator = v.at("update_operator") != 0;
  return o;
}

VertexUpdateOptions vertex_update_options(const ParamValues& v, int threads) {
  VertexUpdateOptions o;
  o.threads = threads;
  const auto m = v.find("vertex_update");  // absent: l0's optional update, always folding-free
  o.method = m != v.end() && static_cast<int>(m->second) == 1 ? VertexUpdateMethod::Orthogonality
                                                              : VertexUpdateMethod::FoldingFree;
  o.eta = v.at("eta");
  o.iterations = static_cast<int>(v.at("vertex_iterations"));
  o.unfold = v.at("unfold_normals") != 0;
  return o;
}

NoiseOptions noise_options(const ParamValues& v) {
  NoiseOptions o;
  o.sigma = v.at("noise");
  require_in(NoiseOptions::kSeed, v.at("seed"), "gaussian noise: seed");  // before the cast to unsigned
  o.seed = static_cast<uint64_t>(v.at("seed"));
  return o;
}

}  // namespace
}  // namespace mf
