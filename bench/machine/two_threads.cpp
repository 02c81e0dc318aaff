// What this machine gives two threads, apart from millsim (docs/scaling.md, Inputs):
// a compute-bound loop that shares nothing (its 2-thread speed-up is the ceiling any
// threaded step can reach here), and the cost of one OpenMP fork-join (a step has
// about 14). Two more probes tell two cores from two hardware threads of one core,
// which a VM's topology does not show: a loop that keeps the floating-point pipes
// busy (16 independent chains) and a random walk over a private 768 kB table (fits
// one core's 1 MB second-level cache, not two tables in one). Both run near 2x on
// two cores and well below it on the two threads of one core. And the round trip of
// one cache line between the two threads: about 140 ns when the host runs the two
// vCPUs on cores that share a last-level cache, about 420 ns when it does not; the
// host moves them between the two placements while a VM runs (docs/performance.md,
// Two placements of the two vCPUs), and millsim's 2-thread step, whose contacts read
// bodies the other thread moved, runs at 1.7x in the first and 1.3x in the second.
// Build and run: bash bench/machine/two_threads.sh
#include <omp.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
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

// Multiply-adds per second over `threads` threads, 16 independent chains each: enough
// work in flight to fill the pipes, so two threads of one core share them.
double pipes_rate(int threads, long per_thread) {
  std::vector<double> out(64 * threads);
  const double t0 = now();
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    double x[16];
    for (int j = 0; j < 16; ++j) x[j] = 1.0 + 0.01 * j + t;
    for (long k = 0; k < per_thread; ++k)
      for (int j = 0; j < 16; ++j) x[j] = x[j] * 0.9999999 + 1e-7;
    double s = 0;
    for (double v : x) s += v;
    out[64 * t] = s;
  }
  const double dt = now() - t0;
  double s = 0;
  for (double v : out) s += v;
  if (s == 42) std::puts("");
  return 16.0 * per_thread * threads / dt;
}

// Dependent loads per second over `threads` threads, each walking its own random
// cycle through a 768 kB table (one cache line per step).
double walk_rate(int threads, long steps) {
  const std::size_t lines = 768 * 1024 / 64;
  std::vector<double> out(64 * threads);
  double dt = 0;
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    std::vector<std::size_t> next(lines * 8);  // one entry per 64-byte line
    std::vector<std::size_t> order(lines);
    for (std::size_t i = 0; i < lines; ++i) order[i] = i;
    unsigned long r = 12345 + t;
    for (std::size_t i = lines - 1; i > 0; --i) {  // a random single cycle (Sattolo)
      r = r * 6364136223846793005UL + 1442695040888963407UL;
      std::swap(order[i], order[(r >> 33) % i]);
    }
    for (std::size_t i = 0; i < lines; ++i) next[8 * order[i]] = 8 * order[(i + 1) % lines];
    std::size_t p = 0;
    for (long k = 0; k < steps; ++k) p = next[p];  // warm the cache
#pragma omp barrier
    const double t0 = now();
    for (long k = 0; k < steps; ++k) p = next[p];
#pragma omp barrier
#pragma omp master
    dt = now() - t0;
    out[64 * t] = static_cast<double>(p);
  }
  double s = 0;
  for (double v : out) s += v;
  if (s == 42) std::puts("");
  return static_cast<double>(steps) * threads / dt;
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

// Nanoseconds for one cache line to go from one thread to the other and back.
double round_trip(int trips) {
  alignas(64) static std::atomic<int> flag{0};
  flag = 0;
  const double t0 = now();
#pragma omp parallel num_threads(2)
  {
    const int t = omp_get_thread_num();
    for (int i = 0; i < trips; ++i) {
      if (t == 0) {
        flag.store(2 * i + 1, std::memory_order_release);
        while (flag.load(std::memory_order_acquire) != 2 * i + 2) {
        }
      } else {
        while (flag.load(std::memory_order_acquire) != 2 * i + 1) {
        }
        flag.store(2 * i + 2, std::memory_order_release);
      }
    }
  }
  return 1e9 * (now() - t0) / trips;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--round-trip") {  // the placement alone (bench/speed_bars.sh)
    std::printf("line round trip between the two threads: %.0f ns\n", round_trip(200000));
    return 0;
  }
  const long n = 40'000'000;
  std::printf("rep  chain 1 thr (it/s)  2 thr  speed-up | pipes 1 thr (op/s)  2 thr  speed-up | "
              "walk 1 thr (loads/s)  2 thr  speed-up | fork-join 2 thr (us) | line round trip (ns)\n");
  for (int rep = 0; rep < 5; ++rep) {
    const double r1 = compute_rate(1, n), r2 = compute_rate(2, n);
    const double p1 = pipes_rate(1, n / 4), p2 = pipes_rate(2, n / 4);
    const double w1 = walk_rate(1, n / 2), w2 = walk_rate(2, n / 2);
    const double fj = fork_join(2, 20000);
    const double rt = round_trip(200000);
    std::printf("%3d  %10.4g %10.4g %6.3f | %10.4g %10.4g %6.3f | %10.4g %10.4g %6.3f | %8.2f | %6.0f\n", rep, r1, r2,
                r2 / r1, p1, p2, p2 / p1, w1, w2, w2 / w1, 1e6 * fj, rt);
  }
}
