// Every parallel region honours `threads` and never asks the runtime for more (issue 18 item 3):
// ctest runs this with OMP_NUM_THREADS=16 (and once with 100000, which crashed in libgomp from a
// region without a count). OpenMP keeps the threads of its pool alive after a region, so the
// OS threads of the process (/proc/self/task) after the calls show the most any region used.
#include <gtest/gtest.h>
#include <chrono>
#include <vector>
#include <unistd.h>
#include <sys/wait.h>
#include <signal.h>

#include <dirent.h>
#include <omp.h>

#include <atomic>
#include <thread>

#include "mesh_denoise.h"
#include "mesh_fixtures.h"
#include "mesh_metrics.h"
#include "mesh_noise.h"
#include "sparsify.h"
#include "threads.h"

using namespace mf;

namespace {

int os_threads() {
  int n = 0;
  if (DIR* d = opendir("/proc/self/task")) {
    while (const dirent* e = readdir(d)) n += e->d_name[0] != '.';
    closedir(d);
  }
  return n;
}

// Every filter family once, with `threads` threads.
void run_everything(int threads) {
  const auto m = mf_test::torus(40, 20);
  const MatrixXdR noisy = add_gaussian_noise(m.V, m.F, {0.2, 1});
  HighOrderOptions ho;
  ho.threads = threads;
  VertexUpdateOptions up;
  up.threads = threads;
  denoise_high_order(noisy, m.F, ho, up);
  BilateralOptions bl;
  bl.threads = threads;
  denoise_bilateral(noisy, m.F, bl, up);
  L0DenoiseOptions l0;
  l0.threads = threads;
  denoise_l0(noisy, m.F, l0);
  const MatrixXdR P = mf_test::wavy_step_cloud(5000, 3);
  SparsifyOptions so;
  so.l0.threads = threads;
  sparsify(P, so);
  so.regularization = SparsifyRegularization::L1;
  so.reduced = SparsifyReduced::L1;
  sparsify(P, so);
  OctreeSparsifyOptions oo;
  oo.threads = threads;
  octree_sparsify(P, oo);
  const ThreadScope scope(threads);  // the error metric takes the caller's count
  denoising_error(noisy, m.F, m.V, m.F);
}

}  // namespace

TEST(Threads, OneThreadRunsOneOsThread) {
  const int before = os_threads();
  ASSERT_GE(before, 1);
  run_everything(1);
  EXPECT_EQ(os_threads(), before) << "a parallel region started threads with threads = 1";
}

TEST(Threads, TwoThreadsNeverMore) {
  const int before = os_threads();
  run_everything(2);
  EXPECT_LE(os_threads(), before + 1);
}

TEST(Threads, DefaultIsAtMostTheProcessors) {
  EXPECT_GE(thread_count(0), 1);
  EXPECT_LE(thread_count(0), omp_get_num_procs());
  EXPECT_EQ(thread_count(3), 3);
  {
    const ThreadScope a(2);
    EXPECT_EQ(scoped_threads(), 2);
    {
      const ThreadScope b(1);
      EXPECT_EQ(scoped_threads(), 1);
    }
    EXPECT_EQ(scoped_threads(), 2);
    {
      const ThreadScope inner(0);  // a filter's inner stage keeps the call's count
      EXPECT_EQ(scoped_threads(), 2);
    }
  }
}

// The default count leaves out only other processes' runnable tasks: this process's own (the
// caller, OpenMP workers still spinning after a region) are not load. A thread in a busy loop
// is always runnable (state R), so it must be seen, and the caller too.
TEST(Threads, OwnRunnableThreadsAreSeen) {
  EXPECT_GE(own_running_threads(), 1);
  std::atomic<bool> stop{false};
  std::atomic<long> spins{0};
  std::thread busy([&] {
    while (!stop.load(std::memory_order_relaxed)) spins.fetch_add(1, std::memory_order_relaxed);
  });
  while (spins.load() == 0) std::this_thread::yield();
  const int seen = own_running_threads();
  stop = true;
  busy.join();
  EXPECT_GE(seen, 2);
}

#if defined(__linux__)
// Busy processes are load at every look: with as many CPU-bound child processes as processors,
// the default is one thread (the repeated looks only forgive tasks that are runnable briefly).
TEST(Threads, BusyProcessesAreLoad) {
  const int procs = omp_get_num_procs();
  std::vector<pid_t> kids;
  for (int i = 0; i < procs; ++i) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      volatile unsigned long x = 0;
      for (;;) x = x + 1;  // killed by the parent
    }
    kids.push_back(pid);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const int n = thread_count(0);
  for (pid_t pid : kids) kill(pid, SIGKILL);
  for (pid_t pid : kids) waitpid(pid, nullptr, 0);
  EXPECT_EQ(n, 1);
}
#endif
