// The declaration of a filter: its parameters (name, type, default, range, help) and its outputs
// (result keys with their types and meaning, new layers, per-vertex attributes). The registry
// (registry.h) pairs each declaration with its run; MeshLab's initParameterList, the Python
// keyword arguments, result classes, docstrings and stubs, the CLI flags and docs/filters.md are
// all generated from it, so nothing else lists parameters or result keys.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace mf {

enum class ParamType {
  Bool,     ///< 0 or 1
  Int,      ///< integer in [min, max]
  Float,    ///< real in [min, max]
  Length,   ///< absolute length in the core; MeshLab shows it as a percentage of the bbox diagonal,
            ///< and `default_value` is that percentage
  Enum,     ///< index into `choices`
  Mesh,     ///< another layer of the document (MeshLab: a layer chooser; Python: the layer id);
            ///< the core gets the layer's matrices in FilterInputs::meshes
};

struct ParamSpec {
  ParamSpec() = default;
  ParamSpec(std::string name_, std::string display_, ParamType type_, double default_value_, double min_, double max_,
            std::vector<std::string> choices_, std::string help_, bool automatic_ = false)
      : name(std::move(name_)), display(std::move(display_)), type(type_), default_value(default_value_), min(min_),
        max(max_), choices(std::move(choices_)), help(std::move(help_)), automatic(automatic_) {}
  std::string name;      ///< snake_case: MeshLab parameter name, CLI --flag, Python keyword
                         ///< (with a trailing _ when it is a Python keyword: lambda_)
  std::string display;   ///< label in MeshLab's dialog
  ParamType type = ParamType::Float;
  double default_value = 0;            ///< the fixed default (for an automatic one: used when named)
  double min = 0, max = 0;             ///< inclusive valid range (Length: in percent)
  std::vector<std::string> choices;    ///< Enum only
  std::string help;
  /// The default is derived from the input at run time by the filter's resolve_automatic hook:
  /// resolve_params leaves the parameter out when it is not given. Python: keyword default None;
  /// CLI: `auto` or a number; MeshLab: a text field whose default is "auto".
  bool automatic = false;
};

/// The value type of a filter output.
enum class OutputType {
  Int,         ///< integer scalar
  Float,       ///< real scalar
  Bool,        ///< true / false
  String,      ///< text
  FloatArray,  ///< 1-D array of reals (per iteration, ...)
  IntArray,    ///< 1-D array of integers (per point, per part, ...)
  Matrix,      ///< rows of reals (#V by 3 vertices, #C by d points, #F by 3 normals)
  Colors,      ///< #V by 3 RGB bytes
};

/// Where an output goes in a document (MeshLab, pymeshlab); the numpy API returns every output.
enum class OutputRole {
  Value,            ///< a result value; scalars are also in the result dict of MeshLab / pymeshlab
                    ///< and in the CLI's --json summary
  Vertices,         ///< #V by 3: the input layer's new vertex positions (its normals are recomputed)
  FaceNormals,      ///< #F by 3: the input layer's new face normals (its vertices do not move)
  Layer,            ///< #C by d: the points of a new layer, labelled "<input> (<layer_label>)"
  VertexAttribute,  ///< #V: a per-vertex scalar of the input layer named `attribute`
  LayerAttribute,   ///< #C: a per-vertex scalar of the new layer named `attribute`
  VertexColors,     ///< #V by 3: the input layer's vertex colours
};

struct OutputSpec {
  OutputSpec() = default;
  OutputSpec(std::string name_, OutputType type_, OutputRole role_, std::string help_, std::string attribute_ = "",
             bool quality_ = false, bool optional_ = false, bool sources_ = false)
      : name(std::move(name_)), type(type_), role(role_), help(std::move(help_)), attribute(std::move(attribute_)),
        quality(quality_), optional(optional_), sources(sources_) {}
  std::string name;  ///< result key (numpy attribute, pymeshlab dict key, CLI --json key)
  OutputType type = OutputType::Float;
  OutputRole role = OutputRole::Value;
  std::string help;
  std::string attribute;  ///< VertexAttribute, LayerAttribute: the attribute's name in MeshLab
  bool quality = false;   ///< VertexAttribute: also the input layer's vertex quality
  bool optional = false;  ///< absent unless a parameter asks for it (then said in `help`)
  /// LayerAttribute: the input point each new point stands for; the new layer carries its (or
  /// its part's) normals, colours and quality (part_attributes.h).
  bool sources = false;
};

struct FilterSpec {
  std::string name;         ///< pymeshlab name, e.g. generate_cut_pursuit_sparsification
  std::string display;      ///< MeshLab menu text
  std::string category;     ///< "Point Set", "Smoothing, Fairing and Deformation", "Quality Measure"
  std::string kind;         ///< "generate" (adds a layer), "apply" (changes the mesh), "compute"
  bool needs_faces = false; ///< a triangle mesh is required (not only points)
  std::string description;  ///< help text: what it does and the paper it implements
  std::vector<ParamSpec> params;
  std::vector<OutputSpec> outputs;
  std::string layer_label;  ///< a Layer output's layer: "<input label> (<layer_label>)"
  // The Python and command-line front doors: the numpy function that runs the filter (several
  // filters may share one, told apart by `python_method`), what it returns ("" = a result object
  // `python_result`, else the name of the one output it returns, or "dict" = the scalar
  // outputs as a dict) and the CLI subcommand.
  std::string python_function;
  std::string python_method;  ///< value of the function's `method` argument ("" = none)
  std::string python_result;  ///< result class name, "dict", or "=<output>" for one output
  std::string cli_command;
};

/// Parameter values by name, as numbers (Bool 0/1, Enum index, Length absolute).
using ParamValues = std::map<std::string, double, std::less<>>;

/// Checks every value in `values` against `spec` (unknown names, range, integrality) and fills
/// in defaults for the missing ones, except automatic ones (left out: the filter's
/// resolve_automatic chooses them). Length parameters are absolute here; `length_scale` turns
/// their percentage default into a length. Throws std::invalid_argument naming the parameter.
ParamValues resolve_params(const FilterSpec& spec, const ParamValues& values, double length_scale);

/// Throws std::invalid_argument naming the parameter unless `x` is a valid value of `p`
/// (absolute for a Length, with `length_scale` the bounding-box diagonal).
void check_param(const FilterSpec& spec, const ParamSpec& p, double x, double length_scale);

}  // namespace mf
