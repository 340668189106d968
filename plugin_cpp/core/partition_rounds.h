// The bookkeeping of one partition round, shared by both Cut Pursuit solvers (cut_pursuit_l0.cpp,
// cut_pursuit.cpp): every unsaturated part is tried in parallel, largest first, and the splits
// are applied in part order, so that the numbering of the parts does not depend on the schedule.
// Parts are segments [begin, end) of a permutation of the points; a split gives each point of
// the segment its sub-part in [0, count).
#pragma once

#include <algorithm>
#include <utility>
#include <vector>

#include "common.h"

namespace mf {

/// result[j] = split(active[j], workspace) for the parts that are not saturated, in parallel
/// (one Workspace per thread); `active` gets those parts, largest first (ties in part order:
/// each result has its own slot, so the order only balances the load). Throws Cancelled after
/// the loop if progress was asked to stop (the remaining parts are then not tried).
template <class Workspace, class PartT, class Fn>
auto split_unsaturated(const std::vector<PartT>& parts, int threads, Progress* progress, std::vector<int>& active,
                       Fn&& split) {
  active.clear();
  for (int c = 0; c < static_cast<int>(parts.size()); ++c)
    if (!parts[c].saturated) active.push_back(c);
  std::stable_sort(active.begin(), active.end(), [&](int a, int b) { return parts[a].size() > parts[b].size(); });
  std::vector<decltype(split(0, std::declval<Workspace&>()))> result(active.size());
#pragma omp parallel num_threads(threads)
  {
    Workspace ws;
#pragma omp for schedule(dynamic, 1)
    for (long long j = 0; j < static_cast<long long>(active.size()); ++j) {
      if (progress && progress->poll()) continue;
      result[j] = split(active[j], ws);
    }
  }
  if (progress) progress->check();
  return result;
}

/// Reorders perm[begin, begin + sub.size()) by sub-part (stable within each, so deterministic)
/// and calls piece(q, b, e) for the sub-parts q = 0 .. count-1 in order, [b, e) being q's
/// segment. `counts` and `tmp` are scratch space.
template <class PieceFn>
void group_by_subpart(std::vector<int>& perm, long long begin, const std::vector<int>& sub, int count,
                      std::vector<long long>& counts, std::vector<int>& tmp, PieceFn&& piece) {
  const long long m = static_cast<long long>(sub.size());
  counts.assign(count + 1, 0);
  for (int q : sub) ++counts[q + 1];
  for (int q = 0; q < count; ++q) counts[q + 1] += counts[q];
  tmp.resize(m);
  for (long long i = 0; i < m; ++i) tmp[counts[sub[i]]++] = perm[begin + i];
  std::copy(tmp.begin(), tmp.end(), perm.begin() + begin);
  long long b = begin;
  for (int q = 0; q < count; ++q) {
    const long long e = begin + counts[q];
    piece(q, b, e);
    b = e;
  }
}

}  // namespace mf
