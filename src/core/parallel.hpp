#pragma once
// Work split into fixed blocks over OpenMP threads. A block's result never
// depends on how many threads ran it, and callers combine the blocks in block
// order (concatenating lists, summing partial sums), so a run gives the same
// bytes for any thread count (docs/numerics.md, Threads).
#include <algorithm>
#include <cstddef>

namespace millsim {

// The step's block sizes: fixed, so the block-order sums are the same for any thread count.
constexpr std::size_t kBodiesPerBlock = 64;
constexpr std::size_t kContactsPerBlock = 256;

// Calls f(block, begin, end) for every block of `size` items out of n, on up to
// `threads` threads; blocks are independent.
template <class F>
void for_blocks(std::size_t n, std::size_t size, int threads, F&& f) {
  const std::size_t blocks = (n + size - 1) / size;
  if (threads <= 1 || blocks <= 1) {
    for (std::size_t k = 0; k < blocks; ++k) f(k, k * size, std::min(n, (k + 1) * size));
    return;
  }
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::size_t k = 0; k < blocks; ++k) f(k, k * size, std::min(n, (k + 1) * size));
}

inline std::size_t block_count(std::size_t n, std::size_t size) { return (n + size - 1) / size; }

}  // namespace millsim
