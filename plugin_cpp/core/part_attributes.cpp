#include "part_attributes.h"

#include <algorithm>
#include <cmath>

namespace mf {

MatrixXdR part_attributes(const MatrixXdR& values, AttributeKind kind, const std::vector<int>& labels,
                          const std::vector<int>& sources, bool nearest) {
  const Eigen::Index n = values.rows(), C = static_cast<Eigen::Index>(sources.size());
  require(static_cast<Eigen::Index>(labels.size()) == n,
          "part attributes: " + std::to_string(labels.size()) + " labels for " + std::to_string(n) + " points");
  for (int s : sources) require(s >= 0 && s < n, "part attributes: a source point is outside [0, #points)");
  MatrixXdR out = MatrixXdR::Zero(C, values.cols());
  if (nearest) {
    for (Eigen::Index c = 0; c < C; ++c) out.row(c) = values.row(sources[static_cast<size_t>(c)]);
    return out;  // a source's own value: already a unit normal, an 8-bit colour
  }
  std::vector<double> count(static_cast<size_t>(C), 0.0);
  for (Eigen::Index u = 0; u < n; ++u) {
    const int c = labels[static_cast<size_t>(u)];
    require(c >= 0 && c < C, "part attributes: a label is outside [0, #parts)");
    out.row(c) += values.row(u);
    count[static_cast<size_t>(c)] += 1;
  }
  for (Eigen::Index c = 0; c < C; ++c) {
    auto row = out.row(c);
    if (kind == AttributeKind::Direction) {
      const double len = row.norm();
      if (len > 0) row /= len;
    } else if (count[static_cast<size_t>(c)] > 0) {
      row /= count[static_cast<size_t>(c)];
      if (kind == AttributeKind::Color)
        for (Eigen::Index j = 0; j < row.size(); ++j) row(j) = std::clamp(std::nearbyint(row(j)), 0.0, 255.0);
    }
  }
  return out;
}

AttributeKind attribute_kind(const std::string& name) {
  if (name == "scalar") return AttributeKind::Scalar;
  if (name == "direction") return AttributeKind::Direction;
  if (name == "color") return AttributeKind::Color;
  throw std::invalid_argument("part attributes: kind must be scalar, direction or color, got '" + name + "'");
}

}  // namespace mf
