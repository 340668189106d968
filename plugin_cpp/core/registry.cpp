#include "registry.h"

#include <stdexcept>

#include "threads.h"

namespace mf {

const std::vector<Filter>& filters() {
  static const std::vector<Filter> all = [] {
    std::vector<Filter> v;
    for (auto family : {sparsify_filters, denoise_filters, noise_filters, test_filters})
      for (auto& f : family()) v.push_back(std::move(f));
    make_automatic(v);
    return v;
  }();
  return all;
}

const Filter& find_filter(std::string_view name) {
  std::string known;
  for (const auto& f : filters()) {
    if (f.spec.name == name) return f;
    known += (known.empty() ? "" : ", ") + f.spec.name;
  }
  throw std::invalid_argument("unknown filter '" + std::string(name) + "' (known: " + known + ")");
}

OutputType output_type(const OutputValue& v) {
  static constexpr OutputType by_index[] = {OutputType::Int,        OutputType::Float,    OutputType::Bool,
                                            OutputType::String,     OutputType::FloatArray, OutputType::IntArray,
                                            OutputType::Matrix,     OutputType::Colors};
  return by_index[v.index()];
}

namespace {
// The declaration is the contract of every front door: a run that breaks it is a bug here.
void check_outputs(const FilterSpec& spec, const FilterResult& r) {
  for (const auto& kv : r) {
    const OutputSpec* o = nullptr;
    for (const auto& s : spec.outputs)
      if (s.name == kv.first) o = &s;
    if (o == nullptr) throw Error(spec.name + ": internal error: undeclared output '" + kv.first + "'");
    if (output_type(kv.second) != o->type)
      throw Error(spec.name + ": internal error: output '" + kv.first + "' has the wrong type");
  }
  for (const auto& o : spec.outputs)
    if (!o.optional && r.find(o.name) == r.end())
      throw Error(spec.name + ": internal error: output '" + o.name + "' is missing");
}
}  // namespace

FilterResult run_filter(const Filter& f, const FilterInputs& in, const ParamValues& given, double length_scale) {
  if (in.mesh.V == nullptr || in.mesh.F == nullptr) throw std::invalid_argument(f.spec.name + ": no input mesh");
  for (const auto& p : f.spec.params)
    if (p.type == ParamType::Mesh && in.meshes.find(p.name) == in.meshes.end())
      throw std::invalid_argument(f.spec.name + ": parameter '" + p.name + "': no mesh given");
  ParamValues values = resolve_params(f.spec, given, length_scale);
  // The default count is looked up once for the whole call: the automatic parameters' noise
  // estimate and the filter's stages (working mesh, orderings, distances: helpers without a
  // `threads` of their own) then run on the same count, without reading /proc again.
  const ThreadScope scope(in.threads);
  FilterResult chosen;
  if (f.resolve_automatic) f.resolve_automatic(in, values, chosen);
  for (const auto& p : f.spec.params) {
    const auto it = values.find(p.name);
    if (it == values.end())
      throw Error(f.spec.name + ": internal error: no value chosen for the automatic parameter '" + p.name + "'");
    if (p.automatic && given.find(p.name) == given.end()) check_param(f.spec, p, it->second, length_scale);
  }
  FilterResult r = f.run(in, values);
  for (auto& kv : chosen) r.insert_or_assign(kv.first, std::move(kv.second));
  check_outputs(f.spec, r);
  return r;
}

}  // namespace mf
