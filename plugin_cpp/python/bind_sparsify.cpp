// The sparsification's utilities: the kNN graph, the label colours and what the new layer's points
// inherit from their parts (the filters themselves
// run through run_filter, bind_common.cpp).
#include <nanobind/eigen/dense.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include "bindings.h"
#include "label_colors.h"
#include "part_attributes.h"
#include "graph.h"

namespace nb = nanobind;
using mf::MatrixXdR;

namespace mfpy {

void bind_sparsify(nb::module_& m) {
  m.def("label_palette", [] { return mf::label_palette(); },
        "The 20 RGB colours (uint8) of color_by_component: part l gets row l mod 20.");
  m.def(
      "label_colors",
      [](nb::DRef<const Eigen::VectorXi> labels) {
        return mf::label_colors(std::vector<int>(labels.data(), labels.data() + labels.size()));
      },
      nb::arg("labels"),
      "#P by 3 uint8 RGB: palette row label mod 20 of each label.");
  m.def(
      "partition_colors",
      [](nb::DRef<const MatrixXdR> P, nb::DRef<const Eigen::VectorXi> labels, nb::DRef<const mf::MatrixX3iR> F,
         int k) {
        return mf::partition_colors(P, F, std::vector<int>(labels.data(), labels.data() + labels.size()), k);
      },
      nb::arg("points"), nb::arg("labels"), nb::arg("faces") = mf::MatrixX3iR(), nb::arg("k") = 8,
      "#P by 3 uint8 RGB of color_by_component: touching parts (kNN graph, or the edges of `faces`) differ.");

  m.def(
      "part_attributes",
      [](nb::DRef<const MatrixXdR> values, const std::string& kind, nb::DRef<const Eigen::VectorXi> labels,
         nb::DRef<const Eigen::VectorXi> sources, bool nearest) {
        return mf::part_attributes(values, mf::attribute_kind(kind),
                                   std::vector<int>(labels.data(), labels.data() + labels.size()),
                                   std::vector<int>(sources.data(), sources.data() + sources.size()), nearest);
      },
      nb::arg("values"), nb::arg("kind"), nb::arg("labels"), nb::arg("sources"), nb::arg("nearest"),
      "#C by m: what each part's point inherits from `values` (#P by m): the row of its source point "
      "(nearest=True, representative nearest_input) or the part's mean; kind 'direction' normalises "
      "(normals), 'color' rounds and clips to [0, 255], 'scalar' keeps the mean.");

  m.def(
      "knn_graph",
      [](nb::DRef<const MatrixXdR> P, int k) {
        mf::KnnGraphOptions o;
        o.k = k;
        MatrixXdR points = P;
        mf::Graph g;
        {
          nb::gil_scoped_release release;
          g = mf::knn_graph(points, o);
        }
        Eigen::MatrixXi e(g.num_edges(), 2);
        for (long long i = 0; i < g.num_edges(); ++i) e(i, 0) = g.src[i], e(i, 1) = g.dst[i];
        nb::dict d;
        d["edges"] = e;
        d["weights"] = Eigen::Map<const Eigen::VectorXd>(g.w.data(), static_cast<Eigen::Index>(g.w.size())).eval();
        d["mean_edge_length"] = g.mean_edge_length;
        return d;
      },
      nb::arg("points"), nb::arg("k") = 8,
      "The symmetrised kNN graph used by the sparsification: undirected edges (u < v) and weights.");
}

}  // namespace mfpy
