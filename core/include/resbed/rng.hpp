/// @file rng.hpp
/// Deterministic, platform-independent random numbers. Every stochastic
/// quantity of a run comes from an Rng seeded by derive_seed(root, name), so
/// a (root seed, stream name) pair always yields the same sequence, on every
/// platform and compiler: only integer arithmetic with fixed-width types, and
/// std::log / std::sqrt / std::cos for normals. No std:: distributions (their
/// algorithms are implementation-defined).
#pragma once

#include <cstdint>
#include <string_view>

namespace resbed {

/// One step of splitmix64 (Steele, Lea, Flood 2014): state += 0x9E3779B97F4A7C15,
/// then the output mix of the new state. Updates `state`, returns the output.
uint64_t splitmix64(uint64_t& state);

/// 64-bit FNV-1a hash of the bytes of `s` (offset basis 0xCBF29CE484222325,
/// prime 0x100000001B3).
uint64_t fnv1a64(std::string_view s);

/// Seed of the named stream of a run:
///   s = root;  a = splitmix64(s);  s = a ^ fnv1a64(name);  return splitmix64(s).
/// Distinct names give (with overwhelming probability) unrelated seeds.
uint64_t derive_seed(uint64_t root, std::string_view name);

/// xoshiro256** 1.0 (Blackman, Vigna 2018). The 256-bit state is filled from
/// the seed by four splitmix64 steps, as recommended by the authors (never
/// all zero). Copyable: a copy continues the same sequence independently.
class Rng {
 public:
  explicit Rng(uint64_t seed);

  /// Next 64 random bits.
  uint64_t next();

  /// Uniform on [0, 1): (next() >> 11) * 2^-53, i.e. a multiple of 2^-53.
  double uniform01();

  /// Uniform on [a, b): a + (b - a) * uniform01().  @pre a <= b.
  double uniform(double a, double b);

  /// Standard normal N(0, 1) by Box-Muller: with u1 = 1 - uniform01() in
  /// (0, 1] and u2 = uniform01(),  sqrt(-2 ln u1) * cos(2 pi u2).
  /// Consumes exactly two next() values per call (no cached second variate).
  double normal();

 private:
  uint64_t s_[4];
};

}  // namespace resbed
