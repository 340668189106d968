// Each part of the module binds itself into meshfilters._core from its own file.
#pragma once

#include <nanobind/nanobind.h>

#include "params.h"
#include "registry.h"

namespace mfpy {
void bind_common(nanobind::module_& m);    // errors, the filter registry (bind_common.cpp)
void bind_sparsify(nanobind::module_& m);  // kNN graph, label colours (bind_sparsify.cpp)
void bind_denoise(nanobind::module_& m);   // the vertex update alone (bind_denoise.cpp)
void bind_io(nanobind::module_& m);        // the text readers' number parser (bind_io.cpp)

/// A result value as Python: arrays as numpy arrays (int32 for IntArray, uint8 for Colors).
nanobind::object to_python(mf::OutputValue&& v);

/// A Python dict of parameter values as numbers (checked and completed by mf::run_filter).
mf::ParamValues values(const std::string& filter, const nanobind::dict& values);
}  // namespace mfpy
