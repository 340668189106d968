// How many threads the core's parallel regions use. Every region names its count
// (num_threads(...)), so that OMP_NUM_THREADS or another library's omp_set_num_threads never
// makes the core start more threads than the caller's `threads` (issue 18: OMP_NUM_THREADS=100000
// with threads=2 crashed in libgomp from a region without a count).
#pragma once

namespace mf {

/// `requested` if > 0. 0 (the default, "all") means the processors this process may run on
/// that no runnable task of another process occupies now (/proc/loadavg less this process's
/// runnable threads; looked at again for up to 5 ms while this process's own workers still spin
/// after a region), at least 1 and at most
/// omp_get_max_threads() (so a user's OMP_NUM_THREADS=1 is honoured, and a huge one is not
/// taken literally); inside a ThreadScope on this thread, 0 is that scope's count. Results never
/// depend on the count.
int thread_count(int requested);

/// This process's threads that are running or runnable now (/proc/self/task/*/stat state R;
/// the caller is one); 0 where /proc is missing.
int own_running_threads();

/// While alive, scoped_threads() on the calling thread returns thread_count(requested): the
/// helpers that take no `threads` of their own (graph builds, orderings, max-flow set-up,
/// distances) use the count of the filter that calls them.
class ThreadScope {
 public:
  explicit ThreadScope(int requested);
  ~ThreadScope();
  ThreadScope(const ThreadScope&) = delete;
  ThreadScope& operator=(const ThreadScope&) = delete;

 private:
  int previous_;
};

/// The innermost ThreadScope's count on this thread, or thread_count(0) outside any.
int scoped_threads();

}  // namespace mf
