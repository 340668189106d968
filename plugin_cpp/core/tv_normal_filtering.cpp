#include "tv_normal_filtering.h"

namespace mf {

void TvOptions::validate() const { AlmOptions::validate("TV normal filtering"); }

NormalFilterResult tv_normal_filtering(const MatrixXdR& V, const MatrixX3iR& F, const TvOptions& opt,
                                       Progress* progress) {
  // [64]: the jump operator (5) with the edge lengths as the measure; no reweighting.
  return alm_normal_filtering(
      V, F, opt, false, kGrad,
      [](const FaceOperators& op, SparseMatrixR&) { return AlmProblem{&op.grad, op.edge_length, &op.grad, op.area}; },
      progress, "TV normal filtering");
}

}  // namespace mf
