// The registry's test filter, compiled in only with -DMF_TEST_FILTER=ON (a test build: see
// tests/test_registry_build.py). It shows that one entry is all a filter needs to appear in
// MeshLab, pymeshlab (plugin and numpy fallback), the numpy API, the CLI and the stubs, and it
// exercises the automatic default: `offset` not given is chosen from the input by
// resolve_automatic, which records what it chose.
#include "registry.h"

namespace mf {

#ifdef MF_TEST_FILTER
namespace {

constexpr const char* kName = "generate_test_offset_copy";

double bbox_diagonal(const MatrixXdR& V) {
  return V.rows() == 0 ? 0.0 : (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
}

FilterResult run(const FilterInputs& in, const ParamValues& v) {
  const MatrixXdR& V = in.V();
  MatrixXdR P = V;
  if (P.cols() > 0) P.col(0).array() += v.at("offset");
  std::vector<int> index(static_cast<size_t>(V.rows()));
  for (size_t i = 0; i < index.size(); ++i) index[i] = static_cast<int>(i);
  FilterResult out;
  out["points"] = std::move(P);
  out["labels"] = index;
  out["representatives"] = std::move(index);
  out["offset_used"] = v.at("offset");
  out["offset_automatic"] = false;  // resolve_automatic sets true when it chose the offset
  return out;
}

void resolve_automatic(const FilterInputs& in, ParamValues& v, FilterResult& chosen) {
  if (v.count("offset")) return;
  const double diagonal = bbox_diagonal(in.V());
  v["offset"] = diagonal / 10;
  chosen["offset_automatic"] = true;
  chosen["offset_estimate"] = diagonal;
}

}  // namespace

std::vector<Filter> test_filters() {
  using T = OutputType;
  using R = OutputRole;
  FilterSpec f;
  f.name = kName;
  f.display = "Test: Offset Copy (registry test build)";
  f.category = "Point Set";
  f.kind = "generate";
  f.description =
      "Test build only: a new layer with a copy of the input points moved by offset along the first axis; each "
      "point is its own part.";
  f.params = {
      {"offset", "Offset", ParamType::Float, 1.0, 0, 1e6, {},
       "Shift along the first axis; automatic: a tenth of the bounding-box diagonal.", true},
  };
  f.outputs = {
      {"points", T::Matrix, R::Layer, "#P by d: the moved copy (the new layer)"},
      {"labels", T::IntArray, R::VertexAttribute, "#P: each point's part (itself)", "test_label", true},
      {"representatives", T::IntArray, R::LayerAttribute, "#P: the input point of each output point", "source_index",
       false, false, true},
      {"offset_used", T::Float, R::Value, "the offset applied"},
      {"offset_automatic", T::Bool, R::Value, "true when the offset was chosen from the input"},
      {"offset_estimate", T::Float, R::Value, "automatic offset only: the bounding-box diagonal it came from", "",
       false, true},
  };
  f.layer_label = "offset copy";
  f.python_function = "offset_copy";
  f.python_result = "SparsifyResult";
  f.cli_command = "offset-copy";
  return {{f, run, resolve_automatic, {}}};
}
#else
std::vector<Filter> test_filters() { return {}; }
#endif

}  // namespace mf
