#include "normal_unfolding.h"

#include <vector>

#include "parallel_chunks.h"

namespace mf {

int unfold_normals(Field3& N, const MatrixX3iR& F, const VertexCorners& around, const Eigen::VectorXd& area,
                   int max_rounds, int threads) {
  const Eigen::Index nf = N.rows();
  std::vector<char> changed(static_cast<size_t>(nf), 0);
  Field3 next = N;
  for (int round = 0; round < max_rounds; ++round) {
    const double turned = sum_chunks(threads, nf, [&](Eigen::Index b, Eigen::Index e) {
      double n = 0;
      for (Eigen::Index f = b; f < e; ++f) {
        // The faces around f's three vertices (edge neighbours twice, f itself left out).
        Eigen::RowVector3d s = Eigen::RowVector3d::Zero();
        for (int k = 0; k < 3; ++k) {
          const int v = F(f, k);
          for (int q = around.start[v]; q < around.start[v + 1]; ++q) {
            const int g = around.corner[q] / 3;
            if (g != f) s += area[g] * N.row(g);
          }
        }
        const double len = s.norm();
        if (len > 0 && N.row(f).dot(s) < kFoldCos * len) {
          next.row(f) = s / len;
          changed[f] = 1;
          ++n;
        } else {
          next.row(f) = N.row(f);
        }
      }
      return n;
    });
    N.swap(next);
    if (turned == 0) break;
  }
  int count = 0;
  for (char c : changed) count += c;
  return count;
}

}  // namespace mf
