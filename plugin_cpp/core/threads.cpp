#include "threads.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#if defined(__linux__)
#include <dirent.h>
#endif

namespace mf {
namespace {

thread_local int scoped = 0;  // 0: no scope

// Runnable tasks on the machine: /proc/loadavg's fourth field ("running/total"), or -1.
int system_running() {
  std::FILE* f = std::fopen("/proc/loadavg", "r");
  if (!f) return -1;
  double l1, l5, l15;
  int running = 0, total = 0;
  const int got = std::fscanf(f, "%lf %lf %lf %d/%d", &l1, &l5, &l15, &running, &total);
  std::fclose(f);
  return got == 5 ? running : -1;
}

// Runnable tasks on the machine outside this process now (0 when they cannot be read), and this
// process's own runnable threads. Ours (the caller, and the OpenMP workers of the last region,
// which spin for a while before they sleep) are not "others": counted, they made a call right
// after another run on one thread on an idle machine (meshfilters diff: 0.67 s against 0.49 s
// on two). They are read first: a worker that goes to sleep between the two reads was counted
// by both, while read the other way round it was counted in /proc/loadavg but no longer as
// ours (a spinning worker only ever goes from running to sleeping here).
struct Look {
  int others = 0, own = 1;
};
Look look() {
  Look l;
  l.own = std::max(1, own_running_threads());
  const int running = system_running();
  l.others = running < 0 ? 0 : std::max(0, running - l.own);
  return l;
}

// Right after a parallel region our OpenMP workers spin for a while (about 2 ms with libgomp's
// defaults) and hold the processors: a kernel task that wakes meanwhile waits behind them,
// runnable, and one look took it for another process, so a call made right after another ran
// on one thread on an idle machine (rabbit TV: in half the calls). So while our own workers
// are still running and something else is seen, look again every millisecond (5 ms at most)
// and keep the least: a CPU-bound process is runnable at every look. Without spinning workers
// (the first call, or every call under load, which ran on one thread) one look decides.
int other_runnable() {
  Look l = look();
  int least = l.others;
  for (int n = 0; n < 5 && least > 0 && l.own > 1; ++n) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    l = look();
    least = std::min(least, l.others);
  }
  return least;
}

}  // namespace

int own_running_threads() {
  int n = 0;
#if defined(__linux__)
  if (DIR* d = opendir("/proc/self/task")) {
    while (const dirent* e = readdir(d)) {
      if (e->d_name[0] == '.') continue;
      const std::string path = std::string("/proc/self/task/") + e->d_name + "/stat";
      std::FILE* f = std::fopen(path.c_str(), "r");
      if (!f) continue;  // the thread ended meanwhile
      char buf[512];
      const size_t len = std::fread(buf, 1, sizeof(buf) - 1, f);
      std::fclose(f);
      buf[len] = 0;
      // "tid (comm) S ...": the state follows the last ')' (comm may hold spaces and parentheses).
      const std::string line(buf);
      const size_t close = line.rfind(')');
      if (close != std::string::npos && close + 2 < line.size() && line[close + 2] == 'R') ++n;
    }
    closedir(d);
  }
#endif
  return n;
}

int thread_count(int requested) {
  if (requested > 0) return requested;
  // Inside a scope, 0 is the count that scope chose for the call: a filter's inner stages
  // (reduced problems, vertex updates, nested scopes) do not read /proc again, which under load
  // cost a time slice now and then (the bunny octree: 23 ms against 15 ms on one thread), nor
  // take a different count midway.
  if (scoped > 0) return scoped;
  const int procs = std::max(1, omp_get_num_procs());
  const int most = std::max(1, std::min(omp_get_max_threads(), procs));
  if (most == 1) return 1;  // OMP_NUM_THREADS=1 or one processor: nothing to look at
  // Only the processors nothing else is running on: a region's barriers wait for its slowest
  // thread, and a thread sharing a core with a busy process is descheduled for whole time
  // slices (issue 13: 2-27x slower than one thread on a loaded 2-core machine). Results do not
  // depend on the count, so this changes only the time.
  return std::max(1, std::min(most, procs - other_runnable()));
}

ThreadScope::ThreadScope(int requested) : previous_(scoped) { scoped = thread_count(requested); }
ThreadScope::~ThreadScope() { scoped = previous_; }

int scoped_threads() { return scoped > 0 ? scoped : thread_count(0); }

}  // namespace mf
