#include "memory_guard.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace mf {
namespace {

std::size_t meminfo_available() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  unsigned long long kb = 0;
  std::string unit;
  while (in >> key >> kb >> unit)
    if (key == "MemAvailable:") return static_cast<std::size_t>(kb) * 1024;
  return 0;
}

// cgroup v2 (memory.max minus memory.current) or v1 (limit minus usage); 0 if none.
std::size_t cgroup_available() {
  auto read = [](const char* path, unsigned long long* v) {
    std::ifstream in(path);
    std::string s;
    if (!(in >> s) || s == "max") return false;
    char* end = nullptr;
    *v = std::strtoull(s.c_str(), &end, 10);
    return end != s.c_str();
  };
  unsigned long long limit = 0, used = 0;
  if (read("/sys/fs/cgroup/memory.max", &limit) && read("/sys/fs/cgroup/memory.current", &used))
    return limit > used ? static_cast<std::size_t>(limit - used) : 1;
  if (read("/sys/fs/cgroup/memory/memory.limit_in_bytes", &limit) &&
      read("/sys/fs/cgroup/memory/memory.usage_in_bytes", &used) && limit < (1ULL << 60))
    return limit > used ? static_cast<std::size_t>(limit - used) : 1;
  return 0;
}

std::string gib(double bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, bytes >= 1 << 30 ? "%.1f GiB" : "%.0f MiB",
                bytes >= 1 << 30 ? bytes / (1 << 30) : bytes / (1 << 20));
  return buf;
}

}  // namespace

std::size_t available_memory() {
  std::size_t avail = meminfo_available();
  const std::size_t cg = cgroup_available();
  if (cg > 0 && (avail == 0 || cg < avail)) avail = cg;
  if (const char* env = std::getenv("MESHFILTERS_MEMORY_LIMIT")) {
    char* end = nullptr;
    errno = 0;
    const unsigned long long cap = std::strtoull(env, &end, 10);
    // A limit that is not a plain number of bytes is refused, not ignored.
    if (end == env || *end != '\0' || errno == ERANGE || env[0] == '-')
      throw std::invalid_argument(std::string("MESHFILTERS_MEMORY_LIMIT must be a number of bytes, got '") +
                                  env + "'");
    if (avail == 0 || cap < avail) avail = static_cast<std::size_t>(cap);
  }
  return avail;
}

void require_memory(double bytes, const std::string& who, const std::string& advice) {
  const std::size_t avail = available_memory();
  if (avail == 0 || bytes <= static_cast<double>(avail)) return;
  throw InsufficientMemory(who + ": this input needs about " + gib(bytes) + " of memory and only " +
                           gib(static_cast<double>(avail)) + " is available; " + advice);
}

// Coefficients: measured peak resident bytes above the input (scripts/bench_memory.py, the
// table in docs/memory.md) per element, times 1.5.
double sparsify_memory_estimate(long long points, int dims, int k) {
  const double n = static_cast<double>(points);
  // l1 (the most) measured 1,260-1,644 bytes per point at k = 8, d = 3 (l0 877-899).
  return 1.5 * (n * (160.0 * k + 16.0 * dims + 120.0));
}

double octree_memory_estimate(long long points, int dims) {
  // Measured 204 bytes per point at d = 3 (1M points), 1,573 at d = 20 (200,000): copies of the
  // coordinates in the working order and the per-point solver state.
  return 1.5 * (static_cast<double>(points) * (80.0 * dims + 40.0));
}

double denoise_memory_estimate(long long vertices, long long faces, bool factorises) {
  // The normal filters measured 475-964 bytes per face once each built only its own operators
  // (w-HO the most; 1,114-1,268 before), l0's factorisations 882-915.
  const double f = static_cast<double>(faces), v = static_cast<double>(vertices);
  return 1.5 * (f * (factorises ? 2600.0 : 1100.0) + 200.0 * v);
}

}  // namespace mf
