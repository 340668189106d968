#include "laplacian_normal_filtering.h"

#include <vector>

namespace mf {

void LaplacianOptions::validate() const { AlmOptions::validate("l1-Laplacian normal filtering"); }

NormalFilterResult laplacian_normal_filtering(const MatrixXdR& V, const MatrixX3iR& F, const LaplacianOptions& opt,
                                              Progress* progress) {
  auto model = [](const FaceOperators& op, SparseMatrixR& U) {
    // Weights of (32): sum over the face neighbours of (N_tau - N_tau_j), an unweighted Laplacian.
    U.resize(op.num_faces(), op.num_faces());
    std::vector<Eigen::Triplet<double>> t;
    for (int f = 0; f < op.num_faces(); ++f)
      for (int k = 0; k < 3; ++k) {
        const int g = op.topo.face_neighbors(f, k);
        if (g < 0) continue;
        t.emplace_back(f, f, 1.0);
        t.emplace_back(f, g, -1.0);
      }
    U.setFromTriplets(t.begin(), t.end());
    return AlmProblem{&op.laplacian, op.area, &U, op.area};
  };
  return alm_normal_filtering(V, F, opt, opt.dynamic_weights, kLaplacian, model, progress,
                              "l1-Laplacian normal filtering");
}

}  // namespace mf
