// Refusing inputs that would need more memory than the machine has, before the large
// allocations: a clear message instead of the kernel's OOM killer ending the user's MeshLab or
// Python session. The estimates are measured peaks per input element (docs/memory.md), with a
// margin.
#pragma once

#include <cstddef>
#include <string>

#include "common.h"

namespace mf {

/// Thrown when a filter's estimated need exceeds the memory available.
class InsufficientMemory : public Error {
 public:
  using Error::Error;
};

/// Bytes this process can still allocate without swapping: MemAvailable (/proc/meminfo), capped
/// by the cgroup memory limit when there is one, and by $MESHFILTERS_MEMORY_LIMIT (bytes; a
/// cap a user can set, and what the tests use). 0 when unknown (then nothing is refused).
std::size_t available_memory();

/// Throws InsufficientMemory, naming `who`, the estimate, what is available and `advice`, if
/// `bytes` exceeds available_memory().
void require_memory(double bytes, const std::string& who, const std::string& advice);

/// Estimated peak bytes of the filters, from measurements (docs/memory.md) with a 1.5x margin.
double sparsify_memory_estimate(long long points, int dims, int k);
double octree_memory_estimate(long long points, int dims);  // no graph
double denoise_memory_estimate(long long vertices, long long faces, bool factorises);

}  // namespace mf
