#include "octree.h"

#include <string>

namespace mf {

CutPursuitOptions octree_options(int levels) {
  require(levels >= 0 && levels <= 64, "octree: levels must be in [0, 64], got " + std::to_string(levels));
  CutPursuitOptions o;
  o.partition = PartitionRegularizer::L1;
  o.alpha = 0;
  o.reduced = ReducedRegularizer::Mean;
  o.beta = 0;
  o.split_components = false;
  o.max_iterations = levels;
  return o;
}

CutPursuitResult octree_cut_pursuit(const MatrixXdR& P, const Graph& g, int levels, Progress* progress) {
  return cut_pursuit(P, g, octree_options(levels), progress);
}

CutPursuitResult octree_cut_pursuit(const MatrixXdR& P, int levels, int threads, Progress* progress) {
  CutPursuitOptions o = octree_options(levels);
  o.threads = threads;
  Graph none;
  none.n = static_cast<int>(P.rows());
  none.offset.assign(static_cast<size_t>(P.rows()) + 1, 0);
  return cut_pursuit(P, none, o, progress);
}

}  // namespace mf
