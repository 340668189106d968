// The vertex update alone (the filters themselves run through run_filter, bind_common.cpp):
// arrays in, a dict out, the GIL released while solving.
#include <nanobind/eigen/dense.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include "bindings.h"
#include "progress.h"
#include "vertex_update.h"

namespace nb = nanobind;
using mf::MatrixXdR;

namespace mfpy {

namespace {
using MatrixXiR = Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

MatrixXdR vertices(const nb::DRef<const MatrixXdR>& V) {
  if (V.cols() != 3) throw std::invalid_argument("V must be #V by 3, got " + std::to_string(V.cols()) + " columns");
  return V;
}
mf::MatrixX3iR faces(const nb::DRef<const MatrixXiR>& F) {
  if (F.rows() > 0 && F.cols() != 3)
    throw std::invalid_argument("F must be #F by 3 (triangles), got " + std::to_string(F.cols()) + " columns");
  mf::MatrixX3iR out(F.rows(), 3);
  for (Eigen::Index i = 0; i < F.rows(); ++i) out.row(i) = F.row(i);
  return out;
}
}  // namespace

void bind_denoise(nb::module_& m) {
  m.def(
      "update_vertices",
      [](nb::DRef<const MatrixXdR> V, nb::DRef<const MatrixXiR> F, nb::DRef<const MatrixXdR> N, const std::string& method,
         double eta, int iterations, bool unfold, nb::object progress) {
        mf::VertexUpdateOptions o;
        if (method == "folding_free") o.method = mf::VertexUpdateMethod::FoldingFree;
        else if (method == "orthogonality") o.method = mf::VertexUpdateMethod::Orthogonality;
        else throw std::invalid_argument("vertex update: method must be 'folding_free' or 'orthogonality', got '" + method + "'");
        o.eta = eta;
        o.iterations = iterations;
        o.unfold = unfold;
        const MatrixXdR v = vertices(V);
        const mf::MatrixX3iR f = faces(F);
        if (N.cols() != 3) throw std::invalid_argument("N must be #F by 3");
        const mf::Field3 n = N;
        mf::VertexUpdateResult r = run_released(progress, [&](mf::Progress* pr) { return mf::update_vertices(v, f, n, o, pr); });
        MatrixXdR moved = std::move(r.V);
        nb::dict d;  // the keys the denoisers declare for their vertex update
        for (auto& kv : mf::vertex_update_result(std::move(moved), std::move(r))) d[kv.first.c_str()] = to_python(std::move(kv.second));
        return d;
      },
      nb::arg("V"), nb::arg("F"), nb::arg("N"), nb::arg("method") = "folding_free",
      nb::arg("eta") = mf::VertexUpdateOptions{}.eta, nb::arg("iterations") = mf::VertexUpdateOptions{}.iterations,
      nb::arg("unfold") = mf::VertexUpdateOptions{}.unfold, nb::arg("progress") = nb::none(),
      "Moves the vertices so that the face normals follow N (#F by 3): the folding-free update (30) "
      "or the orthogonality update (29); the folding-free one first turns back target normals that fold "
      "the surface when unfold (normal_unfolding.h). Returns the vertex update's keys of the denoisers' result "
      "(mf::vertex_update_result).");
}

}  // namespace mfpy
