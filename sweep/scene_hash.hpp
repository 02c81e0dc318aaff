#pragma once
// FNV-1a (64 bit) of a text, as 16 hex digits: a stable name for a resolved scene
// in the catalogue. An identity, not a security hash.
#include <cstdint>
#include <cstdio>
#include <string>

namespace millsim::sweep {

inline std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

}  // namespace millsim::sweep
