// A counter-based random generator (SplitMix64): the same numbers on every platform, compiler and
// standard library, so a seeded draw can be replayed from its key alone.
#pragma once

#include <cstdint>
#include <string>

namespace atlas {

/// SplitMix64's output function applied to `x`: a well-mixed 64-bit value for any counter or key.
inline uint64_t splitmix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// 64-bit FNV-1a hash of `s`: turns a name (a mesh id, a key) into a generator key.
inline uint64_t fnv1a(const std::string& s) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}

/// A double in [0, 1) from the top 53 bits of `x`.
inline double unit_interval(uint64_t x) { return static_cast<double>(x >> 11) * 0x1.0p-53; }

}  // namespace atlas
