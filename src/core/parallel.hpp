#pragma once
// Work split into fixed blocks over OpenMP threads. A block's result never
// depends on how many threads ran it, and callers combine the blocks in block
// order (concatenating lists, summing partial sums), so a run gives the same
// bytes for any thread count (docs/numerics.md, Threads).
#include <algorithm>
#include <cstddef>

#include <omp.h>

namespace millsim {

// The step's block sizes: fixed, so the block-order sums are the same for any thread count.
constexpr std::size_t kBodiesPerBlock = 64;
constexpr std::size_t kContactsPerBlock = 256;

inline std::size_t block_count(std::size_t n, std::size_t size) { return (n + size - 1) / size; }

// The thread of `threads` that runs block k of `blocks` in for_blocks: contiguous
// shares, so a thread meets the same bodies in every stage of a step, in its own cache.
inline int block_owner(std::size_t k, std::size_t blocks, int threads) {
  return static_cast<int>(k * static_cast<std::size_t>(threads) / blocks);
}

// Calls f(block, begin, end) for every block of `size` items out of n, on up to
// `threads` threads; blocks are independent.
template <class F>
void for_blocks(std::size_t n, std::size_t size, int threads, F&& f) {
  const std::size_t blocks = block_count(n, size);
  if (threads <= 1 || blocks <= 1) {
    for (std::size_t k = 0; k < blocks; ++k) f(k, k * size, std::min(n, (k + 1) * size));
    return;
  }
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    for (std::size_t k = 0; k < blocks; ++k) {
      const int o = block_owner(k, blocks, nt);
      if (o > t) break;
      if (o == t) f(k, k * size, std::min(n, (k + 1) * size));
    }
  }
}

// As for_blocks, but block k goes to the thread that for_blocks gives body block
// body_block(k) of `body_blocks`: work on a body's contacts runs where its per-body
// stages ran. Blocks stay independent, so the result is the same however they fall.
template <class B, class F>
void for_blocks_by_body(std::size_t n, std::size_t size, int threads, std::size_t body_blocks, B&& body_block, F&& f) {
  const std::size_t blocks = block_count(n, size);
  if (threads <= 1 || blocks <= 1 || body_blocks == 0) return for_blocks(n, size, threads, f);
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    for (std::size_t k = 0; k < blocks; ++k)
      if (block_owner(std::min(body_block(k), body_blocks - 1), body_blocks, nt) == t)
        f(k, k * size, std::min(n, (k + 1) * size));
  }
}

}  // namespace millsim
