// What this machine gives two threads, apart from millsim (docs/scaling.md, Inputs):
// a compute-bound loop that shares nothing (its 2-thread speed-up is the ceiling any
// threaded step can reach here), and the cost of one OpenMP fork-join (a step has
// about 14). Build and run: bash bench/machine/two_threads.sh
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// A dependent chain of divides and roots, as the tangential law's: no memory traffic.
double chain(long n, double x) {
  for (long k = 0; k < n; ++k) x = std::sqrt(x * 1.0000001 + 0.5) / (1.0 + 1e-9 * x);
  return x;
}

// Iterations per second summed over `threads` threads, each with its own chains.
double compute_rate(int threads, long per_thread) {
  std::vector<double> out(64 * threads);
  const double t0 = now();
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    double a = 1 + t, b = 2 + t, c = 3 + t, d = 4 + t;  // four chains: some overlap, as real code has
    for (long k = 0; k < per_thread; k += 1000) {
      a = chain(1000, a);
      b = chain(1000, b);
      c = chain(1000, c);
      d = chain(1000, d);
    }
    out[64 * t] = a + b + c + d;
  }
  const double dt = now() - t0;
  double s = 0;
  for (double v : out) s += v;
  if (s == 42) std::puts("");  // keep the work
  return 4.0 * per_thread * threads / dt;
}

// Seconds per empty parallel region with a barrier, `threads` threads.
double fork_join(int threads, int regions) {
  volatile int sink = 0;
  const double t0 = now();
  for (int r = 0; r < regions; ++r) {
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int k = 0; k < threads; ++k) sink = sink + k;
  }
  return (now() - t0) / regions;
}

}  // namespace

int main() {
  const long n = 40'000'000;
  std::printf("rep  compute 1 thread (it/s)  2 threads (it/s)  speed-up  fork-join 2 threads (us)\n");
  for (int rep = 0; rep < 5; ++rep) {
    const double r1 = compute_rate(1, n), r2 = compute_rate(2, n);
    const double fj = fork_join(2, 20000);
    std::printf("%3d  %24.4g  %16.4g  %8.3f  %24.2f\n", rep, r1, r2, r2 / r1, 1e6 * fj);
  }
}
