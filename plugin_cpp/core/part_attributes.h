// What a sparsified point inherits from the input points of its part: the one definition of the
// new layer's normals, colours, quality and custom scalars, for the MeshLab plugin, the numpy
// fallback of pymeshlab_plugin and the CLI's output files alike.
#pragma once

#include <string>
#include <vector>

#include "graph.h"

namespace mf {

/// How a part's value is formed from its points' values: as is (Scalar), normalised, a zero
/// sum staying zero (Direction: normals), rounded and clipped to [0, 255] (Color, 8-bit channels).
enum class AttributeKind { Scalar, Direction, Color };

/// #C by m: per part c, row sources[c] of `values` (#P by m) when `nearest` (representative =
/// nearest_input), else the mean of the rows u with labels[u] == c (representative = mean, the
/// octree), then shaped by `kind`. Throws std::invalid_argument when labels has not #P entries
/// in [0, #C) or a source is outside [0, #P).
MatrixXdR part_attributes(const MatrixXdR& values, AttributeKind kind, const std::vector<int>& labels,
                          const std::vector<int>& sources, bool nearest);

/// "scalar", "direction" or "color" (the Python name); throws std::invalid_argument otherwise.
AttributeKind attribute_kind(const std::string& name);

}  // namespace mf
