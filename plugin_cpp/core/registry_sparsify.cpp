// The sparsification filters: generate_cut_pursuit_sparsification (mf::sparsify, every variant)
// and generate_octree_sparsification (mf::octree_sparsify). Defaults come from the options
// structs (sparsify.h), so they are declared once.
#include <utility>

#include "registry.h"
#include "sparsify.h"

namespace mf {
namespace {

CutPursuitL0Options cut_pursuit_l0_options(const ParamValues& v);
SparsifyOptions sparsify_options(const ParamValues& v);
OctreeSparsifyOptions octree_sparsify_options(const ParamValues& v);

/// The outputs both filters share (both return a CutPursuitResult); `label` names the input
/// layer's per-vertex attribute, `colors` adds the optional vertex colours.
std::vector<OutputSpec> sparsify_outputs(const char* label, bool colors) {
  using T = OutputType;
  using R = OutputRole;
  std::vector<OutputSpec> o = {
      {"points", T::Matrix, R::Layer,
       "#C by d: one point per part (the new layer): its reduced solution, the mean of its input points for "
       "reduced = mean, debias and the octree; with representative = nearest_input the input point nearest to it"},
      {"labels", T::IntArray, R::VertexAttribute,
       "#P: the part of each input point, in [0, #C) (MeshLab: the input layer's vertex attribute and quality)",
       label, true},
      {"representatives", T::IntArray, R::LayerAttribute,
       "#C: the index of the input point nearest to each part's mean (MeshLab: the new layer's vertex attribute)",
       "source_index", false, false, true},
      {"sizes", T::IntArray, R::Value, "#C: input points per part"},
      {"input_points", T::Int, R::Value, "#P: points of the input"},
      {"components", T::Int, R::Value, "#C: parts, i.e. points of the output"},
      {"iterations", T::Int, R::Value, "rounds run"},
      {"converged", T::Bool, R::Value, "true when no cut could lower the energy any more (else max_iterations stopped it)"},
      {"final_energy", T::Float, R::Value, "the last entry of energy"},
      {"energy", T::FloatArray, R::Value,
       "J (J0 for l0) in normalised units at the start and after each round, never increasing"},
      {"scale", T::Float, R::Value,
       "the length the coordinates were divided by, the unit of energy: the mean edge length of the graph (the "
       "octree builds none: 1, or the power of two of coordinates near 1e-160 or 1e200)"},
      {"alpha", T::Float, R::Value, "the alpha used (the one found when target_points was given)"},
      {"beta", T::Float, R::Value,
       "the reduced problem's beta used (0 for reduced = mean; with target_points it keeps its ratio to alpha)"},
      {"solves", T::Int, R::Value, "Cut Pursuit runs (more than one when searching alpha for target_points)"},
      {"target_reached", T::Bool, R::Value, "false when no alpha gave target_points within 1 %"},
      {"adjusted_from", T::Int, R::Value,
       "> 0 when the count jumped across target_points as alpha varied and the result with this many points was "
       "merged down to it (l1, TV, l2 variants)"},
      {"message", T::String, R::Value,
       "with target_points: empty, or why the target was missed or adjusted, with the two neighbouring counts the "
       "search found and their alphas"},
      {"seconds", T::Float, R::Value, "wall-clock time of the graph and the solve"},
      {"seconds_graph", T::Float, R::Value, "wall-clock time of the graph"},
      {"seconds_solve", T::Float, R::Value, "wall-clock time of Cut Pursuit"},
  };
  if (colors)
    o.push_back({"colors", T::Colors, R::VertexColors,
                 "with color_by_component only: #P by 3 RGB, a palette colour per part, touching parts in "
                 "different colours (partition_colors, on the filter's graph)",
                 "", false, true});
  return o;
}

/// `colors`: the optional vertex colours (empty: not asked for).
FilterResult sparsify_result(CutPursuitResult&& r, long long input_points, MatrixX3u8R colors = {}) {
  FilterResult out;
  if (colors.rows() > 0) out["colors"] = std::move(colors);
  out["components"] = static_cast<long long>(r.points.rows());
  out["points"] = std::move(r.points);
  out["labels"] = std::move(r.labels);
  out["representatives"] = std::move(r.representatives);
  out["sizes"] = std::move(r.sizes);
  out["input_points"] = input_points;
  out["iterations"] = static_cast<long long>(r.iterations);
  out["converged"] = r.converged;
  out["final_energy"] = r.energy.empty() ? 0.0 : r.energy.back();
  out["energy"] = std::move(r.energy);
  out["scale"] = r.scale;
  out["alpha"] = r.alpha;
  out["beta"] = r.beta;
  out["solves"] = static_cast<long long>(r.solves);
  out["target_reached"] = r.target_reached;
  out["adjusted_from"] = r.adjusted_from;
  out["message"] = std::move(r.message);
  out["seconds"] = r.seconds_graph + r.seconds_solve;
  out["seconds_graph"] = r.seconds_graph;
  out["seconds_solve"] = r.seconds_solve;
  return out;
}

/// The fields both filters share: a Point Set filter adding a layer "<input> (<layer>)", run by the
/// numpy function and CLI command `function`, with the outputs of sparsify_outputs(label, colors).
FilterSpec point_set_filter(const char* name, const char* display, const char* function, const char* layer,
                            const char* label, bool colors) {
  FilterSpec f;
  f.name = name;
  f.display = display;
  f.category = "Point Set";
  f.kind = "generate";
  f.outputs = sparsify_outputs(label, colors);
  f.layer_label = layer;
  f.python_function = f.cli_command = function;
  f.python_result = "SparsifyResult";
  return f;
}

FilterResult run_cut_pursuit(const FilterInputs& in, const ParamValues& v) {
  SparsifyOptions opt = sparsify_options(v);
  opt.l0.threads = in.threads;
  // The faces only when the graph is made of them (a point cloud gives none: the core says so).
  const MatrixX3iR none;
  const MatrixX3iR& F = opt.graph == SparsifyGraph::MeshEdges ? in.F() : none;
  CutPursuitResult r = sparsify(in.V(), F, opt, in.progress);
  // Touching parts in different colours (label_colors.h), on the graph the filter used.
  MatrixX3u8R colors;
  if (v.at("color_by_component") != 0) colors = partition_colors(in.V(), F, r.labels, opt.l0.k);
  return sparsify_result(std::move(r), in.V().rows(), std::move(colors));
}

FilterResult run_octree(const FilterInputs& in, const ParamValues& v) {
  OctreeSparsifyOptions opt = octree_sparsify_options(v);
  opt.threads = in.threads;
  return sparsify_result(octree_sparsify(in.V(), opt, in.progress), in.V().rows());
}

}  // namespace

// Long: the declaration table of the sparsifiers (one entry each, parameters listed once), not logic.
std::vector<Filter> sparsify_filters() {
  const SparsifyOptions s{};
  const CutPursuitL0Options& d = s.l0;
  // released label (README, docs); rename is the lead's call
  FilterSpec cp = point_set_filter("generate_cut_pursuit_sparsification", "Cut Pursuit Sparsification (weighted l0)",
                                   "sparsify", "cut pursuit", "cut_pursuit_label", true);
  cp.description =
      "Sparsifies a point cloud by Cut Pursuit (Tenbrinck, Gaede, Burger 2019, Algorithms 3 and 8): "
      "on the k-nearest-neighbour graph (or the graph of a mesh's edges) with weights 1/|p-q|^2 it minimises "
      "J(f) = 1/2 |f - f0|^2 + alpha R(f) over functions constant on parts, splitting the parts "
      "coarse-to-fine by minimum cuts and solving a reduced problem min 1/2 |P c - f0|^2 + beta Q(c) "
      "on the graph of parts. R is the weighted l0 jump count (default; each part becomes the "
      "mean of its points), anisotropic l1, isotropic TV or the l2 (Laplacian) energy; Q is the "
      "mean, l2, l1 or TV. A new layer holds one point per part; the input layer gets the part "
      "of each point as a per-vertex attribute (and in vertex quality).";
  cp.params = {
      {"alpha", "Regularization (alpha)", ParamType::Float, d.alpha, d.kAlpha.min, d.kAlpha.max, {},
       "Weight of R in J(f) = 1/2 |f - f0|^2 + alpha R(f) (for l0: alpha sum w [f(u) != f(v)]). "
       "Larger alpha gives fewer, larger parts. Coordinates are divided by the mean kNN edge "
       "length first, so alpha does not depend on the cloud's scale or units; alpha = 0 keeps "
       "every distinct point."},
      {"k", "Neighbours (k)", ParamType::Int, static_cast<double>(d.k), d.kK.min, d.kK.max, {},
       "Nearest neighbours per point in the graph (symmetrised). The paper uses 8."},
      {"max_iterations", "Max iterations", ParamType::Int, static_cast<double>(d.max_iterations),
       d.kMaxIterations.min, d.kMaxIterations.max, {},
       "Cut-and-reduce rounds at most; the solver stops earlier when no cut lowers the energy."},
      {"target_points", "Target point count", ParamType::Int, static_cast<double>(d.target_points),
       d.kTargetPoints.min, d.kTargetPoints.max, {},
       "0: use alpha as given. N > 0: search alpha (the graph is built once; alpha is the first "
       "guess) so that the output has N points within 1 %; the result says which alpha and how "
       "many solves it took. Every variant; beta keeps its ratio to alpha (beta = alpha with the "
       "defaults, so with Q = R the search solves J itself)."},
      {"representative", "Representative", ParamType::Enum, static_cast<double>(d.representative), 0, 1,
       {"mean", "nearest_input"},
       "What stands for a part: its reduced solution (the mean of its points for the reduced "
       "problem 'mean'), or the input point nearest to the mean of its points, so that colours, "
       "normals and other attributes carry over."},
      {"merge", "Merge adjacent parts", ParamType::Bool, d.merge ? 1.0 : 0.0, 0, 1, {},
       "l0 with means only: after the splits, merge adjacent parts while that lowers J0 (not in the "
       "paper; reaches the energy of the parallel cut pursuit peers)."},
      {"split_alpha_ratio", "Over-split ratio", ParamType::Float, d.split_alpha_ratio, d.kSplitAlphaRatio.min,
       d.kSplitAlphaRatio.max, {},
       "l0 with means only: splits are made at alpha times this ratio, then the merge runs at "
       "alpha. 1 = the paper's rule (J0 decreases at every round); 0.7 gives a few percent lower "
       "final J0 with more points, J0 at alpha then not monotone during the splits."},
      {"regularization", "Partition regularizer (R)", ParamType::Enum, static_cast<double>(s.regularization), 0, 3,
       {"l0", "l1", "tv", "l2"},
       "R in J(f): l0 = weighted jump count sum w [f(u) != f(v)] (Algorithm 8); l1 = anisotropic "
       "sum sqrt(w) |f(v) - f(u)|_1 (d cuts per part); tv = isotropic sum sqrt(w) |f(v) - f(u)|_2 "
       "(cut along the 2-means direction); l2 = 1/2 sum w |f(v) - f(u)|^2 (differentiable: "
       "refines towards single points, for completeness rather than sparsification)."},
      {"reduced", "Reduced problem (Q)", ParamType::Enum, static_cast<double>(s.reduced), 0, 3,
       {"mean", "l2", "l1", "tv"},
       "Q of the reduced problem on the graph of parts, with summed weights: mean = the mean of "
       "each part's points (beta unused); l2 = Laplacian smoothing of the parts; l1 / tv as for R. "
       "l1 and tv shrink the cloud as beta grows (see debias)."},
      {"beta", "Reduced regularization (beta)", ParamType::Float, s.beta, s.kBeta.min, s.kBeta.max, {},
       "Weight of Q in the reduced problem (unused for reduced = mean; 0 gives the means). "
       "Dimensionless like alpha (same normalisation); beta = alpha with Q = R solves J itself."},
      {"solver", "Reduced solver", ParamType::Enum, static_cast<double>(s.solver), 0, 1, {"ppd", "pd"},
       "Primal-dual method for the reduced problem: ppd = diagonally preconditioned (Section 3.4, "
       "far fewer iterations), pd = plain Chambolle-Pock with a power-iteration step size."},
      {"debias", "Debias", ParamType::Bool, s.debias ? 1.0 : 0.0, 0, 1, {},
       "Return the mean of each part's points instead of its reduced solution (Section 4.5): keeps "
       "the partition, undoes the shrinkage of l1 / tv."},
      {"graph", "Graph", ParamType::Enum, static_cast<double>(s.graph), 0, 1, {"knn", "mesh_edges"},
       "The graph of J: knn = every point joined to its k nearest (symmetrised); mesh_edges = the "
       "edges of the input's triangles (a mesh layer; numpy: faces=F; CLI: a mesh file), k unused, "
       "points in no triangle stay parts of their own. Both weight an edge by 1/|p-q|^2. On a mesh, "
       "parts then follow the surface and never join points across a thin gap."},
      {"color_by_component", "Color input by component", ParamType::Bool, 0.0, 0, 1, {},
       "MeshLab / pymeshlab: on success, also set the input layer's vertex colours from their part "
       "(one of Kelly's 20 colours of maximum contrast per part, chosen so that touching parts differ); "
       "its coordinates are untouched. CLI: colours the --labels file. numpy: result.colors (the same as "
       "meshfilters.sparsify.partition_colors(points, result.labels))."},
  };

  const OctreeSparsifyOptions o{};
  FilterSpec oc = point_set_filter("generate_octree_sparsification", "Octree Sparsification (Cut Pursuit, alpha = beta = 0)",
                                   "octree", "octree", "octree_label", false);
  oc.description =
      "Sparsifies a point cloud by recursive mean splitting (Tenbrinck, Gaede, Burger 2019, "
      "Section 4.1): levels times, every cell is split at the mean of its points along every axis "
      "(up to 2^d children), and each cell is replaced by the mean of its points. Computed as Cut "
      "Pursuit with alpha = beta = 0 and cells not split into graph components (Figure 1d). "
      "A new layer holds one point per cell; the input layer gets the cell of each point as a "
      "per-vertex attribute (and in vertex quality).";
  oc.params = {
      {"levels", "Levels", ParamType::Int, static_cast<double>(o.levels), o.kLevels.min, o.kLevels.max, {},
       "Splitting rounds: at most 2^(d levels) cells (8^levels in 3-D); cells that cannot split stay."},
  };
  return {{cp, run_cut_pursuit, {}, [](const ParamValues& v) { sparsify_options(v).validate(); }},
          {oc, run_octree, {}, [](const ParamValues& v) { octree_sparsify_options(v).validate(); }}};
}

namespace {

CutPursuitL0Options cut_pursuit_l0_options(const ParamValues& v) {
  CutPursuitL0Options o;
  o.alpha = v.at("alpha");
  o.k = static_cast<int>(v.at("k"));
  o.max_iterations = static_cast<int>(v.at("max_iterations"));
  o.target_points = static_cast<long long>(v.at("target_points"));
  o.representative = static_cast<Representative>(static_cast<int>(v.at("representative")));
  o.merge = v.at("merge") != 0;
  o.split_alpha_ratio = v.at("split_alpha_ratio");
  return o;
}

SparsifyOptions sparsify_options(const ParamValues& v) {
  SparsifyOptions o;
  o.l0 = cut_pursuit_l0_options(v);
  o.regularization = static_cast<SparsifyRegularization>(static_cast<int>(v.at("regularization")));
  o.reduced = static_cast<SparsifyReduced>(static_cast<int>(v.at("reduced")));
  o.beta = v.at("beta");
  o.solver = static_cast<SparsifySolver>(static_cast<int>(v.at("solver")));
  o.debias = v.at("debias") != 0;
  o.graph = static_cast<SparsifyGraph>(static_cast<int>(v.at("graph")));
  return o;
}

OctreeSparsifyOptions octree_sparsify_options(const ParamValues& v) {
  OctreeSparsifyOptions o;
  o.levels = static_cast<int>(v.at("levels"));
  return o;
}

}  // namespace
}  // namespace mf
