#include "high_order_normal_filtering.h"

namespace mf {

void HighOrderOptions::validate() const { AlmOptions::validate("high-order normal filtering"); }

NormalFilterResult high_order_normal_filtering(const MatrixXdR& V, const MatrixX3iR& F, const HighOrderOptions& opt,
                                               Progress* progress) {
  return alm_normal_filtering(
      V, F, opt, opt.dynamic_weights, kGrad2,
      [](const FaceOperators& op, SparseMatrixR&) { return AlmProblem{&op.grad2, op.line_length, &op.grad2, op.area}; },
      progress, "high-order normal filtering");
}

}  // namespace mf
