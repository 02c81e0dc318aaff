#pragma once
// How millsim asks the C library and the kernel for memory (docs/performance.md, measure on
// long lab files).
namespace millsim::apps {

// Keep freed buffers of up to 32 MB for reuse rather than returning them to the kernel.
// Call once, first thing in main.
void set_memory_policy();

}  // namespace millsim::apps
