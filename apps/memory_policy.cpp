#include "memory_policy.hpp"

#include <malloc.h>

namespace millsim::apps {

void set_memory_policy() {
  // `measure` on a million-row lab file allocates and frees series of 8-32 MB a dozen times.
  // glibc's defaults (mmap above a threshold that starts at 128 kB, trim above 128 kB) handed each
  // back to the kernel, so every new one was fresh page faults. Up to 32 MB (glibc's most) blocks
  // come from the heap, and the heap is not trimmed below 1 GB.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

}  // namespace millsim::apps
