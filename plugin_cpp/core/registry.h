// The filter registry: every filter of the package is one entry, its declaration (params.h:
// parameters and outputs) and a host-free run (matrices and values in, a result out). The
// MeshLab plugin, the Python module (and through it the numpy API, the pymeshlab fallback, the
// CLI, the docs and the stubs) all read this one table. Adding a filter = one entry (in a
// registry_*.cpp file, listed in registry.cpp) and its algorithm file.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "common.h"
#include "graph.h"
#include "label_colors.h"
#include "params.h"

namespace mf {

/// A mesh given to a filter: #V by 3 (or #V by d for clouds) vertices and #F by 3 faces (empty
/// for a point cloud).
struct MeshRef {
  const MatrixXdR* V = nullptr;
  const MatrixX3iR* F = nullptr;
};

/// What a filter runs on.
struct FilterInputs {
  MeshRef mesh;                            ///< the current layer
  std::map<std::string, MeshRef> meshes;   ///< one per Mesh parameter, by parameter name
  int threads = 0;                         ///< OpenMP threads, 0 = all; results do not depend on it
  Progress* progress = nullptr;
  const MatrixXdR& V() const { return *mesh.V; }
  const MatrixX3iR& F() const { return *mesh.F; }
};

/// One output value; the alternative follows OutputType (Int, Float, Bool, String, FloatArray,
/// IntArray, Matrix, Colors).
using OutputValue = std::variant<long long, double, bool, std::string, std::vector<double>, std::vector<int>,
                                 MatrixXdR, MatrixX3u8R>;

/// The outputs of one run, by OutputSpec::name.
using FilterResult = std::map<std::string, OutputValue, std::less<>>;

struct Filter {
  FilterSpec spec;
  /// The filter on `in` with `values` resolved (every parameter present, lengths absolute).
  std::function<FilterResult(const FilterInputs& in, const ParamValues& values)> run;
  /// Optional: puts a value into `values` for every automatic parameter not given, chosen from
  /// the input, and records in `result` what was chosen and from which estimate (declared
  /// outputs). Runs before `run`; the outputs it sets are kept.
  std::function<void(const FilterInputs& in, ParamValues& values, FilterResult& result)> resolve_automatic;
  /// The options' own validate() on resolved values (the ranges both read: range.h); for the
  /// test that the declaration and validate() agree.
  std::function<void(const ParamValues& values)> validate;
};

/// Every filter, in menu order.
const std::vector<Filter>& filters();
/// The filter named `name`; throws std::invalid_argument naming the known ones otherwise.
const Filter& find_filter(std::string_view name);

/// Runs `f`: resolves `given` (resolve_params; lengths absolute, `length_scale` for their
/// percentage defaults), lets resolve_automatic choose the automatic parameters not given, runs,
/// and checks the result against the declared outputs (an undeclared key, a missing one or a
/// wrong type is an internal mf::Error). Throws std::invalid_argument for bad values or input,
/// Cancelled when progress asks to stop.
FilterResult run_filter(const Filter& f, const FilterInputs& in, const ParamValues& given, double length_scale);

struct VertexUpdateResult;  // vertex_update.h

/// The vertex update's part of every denoiser's result (V, flipped_vs_filtered, vertex_iterations,
/// vertex_energy, as the denoisers declare them); the Python module's update_vertices returns it.
FilterResult vertex_update_result(MatrixXdR&& V, VertexUpdateResult&& u);

/// The OutputType an OutputValue holds.
OutputType output_type(const OutputValue& v);

// The families of entries (registry_*.cpp), in menu order.
std::vector<Filter> sparsify_filters();  ///< registry_sparsify.cpp
std::vector<Filter> denoise_filters();   ///< registry_denoise.cpp
std::vector<Filter> noise_filters();     ///< registry_noise.cpp: compute_noise_estimate
/// Marks the parameters that auto_params.h chooses as automatic and hooks the rule in as
/// resolve_automatic (registry_noise.cpp).
void make_automatic(std::vector<Filter>& filters);
std::vector<Filter> test_filters();      ///< registry_test.cpp: only with MF_TEST_FILTER (a test build)

}  // namespace mf
