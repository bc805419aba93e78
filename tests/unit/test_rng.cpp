// Rng / derive_seed: bit-exact reproducibility and basic statistics.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "resbed/rng.hpp"

namespace resbed {
namespace {

TEST(Rng, Fnv1aKnownValues) {
  // Published FNV-1a 64 test vectors.
  EXPECT_EQ(fnv1a64(""), 0xCBF29CE484222325ULL);
  EXPECT_EQ(fnv1a64("a"), 0xAF63DC4C8601EC8CULL);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171F73967E8ULL);
}

TEST(Rng, Splitmix64KnownValues) {
  // Reference splitmix64 from seed 1234567 (Vigna's splitmix64.c).
  uint64_t s = 1234567;
  EXPECT_EQ(splitmix64(s), 6457827717110365317ULL);
  EXPECT_EQ(splitmix64(s), 3203168211198807973ULL);
}

TEST(Rng, PinnedFirstOutputs) {
  // Computed once with this implementation (xoshiro256** seeded by splitmix64
  // from 42) and cross-checked against an independent Python transcription of
  // the reference algorithm; any change breaks reproducibility of recorded runs.
  Rng r(42);
  EXPECT_EQ(r.next(), 1546998764402558742ULL);
  EXPECT_EQ(r.next(), 6990951692964543102ULL);
  EXPECT_EQ(r.next(), 12544586762248559009ULL);
  EXPECT_EQ(r.next(), 17057574109182124193ULL);
  // Integer arithmetic and one exact scaling: bit-exact everywhere.
  EXPECT_EQ(r.uniform01(), 0.99180391428210279);
  EXPECT_EQ(r.uniform(-1.0, 3.0), 2.0789578417369698);
  // Box-Muller goes through libm log/cos/sqrt; glibc gives these exact values,
  // another libm may differ in the last bits, hence DOUBLE_EQ (4 ulp).
  EXPECT_DOUBLE_EQ(r.normal(), 0.93696242502589533);
  EXPECT_DOUBLE_EQ(r.normal(), -1.4659604229447887);
}

TEST(Rng, PinnedDerivedSeeds) {
  // Computed once with this implementation.
  EXPECT_EQ(derive_seed(42, "plant.noise"), 4209099864811103357ULL);
  EXPECT_EQ(derive_seed(42, "agent.1"), 16766691428227378743ULL);
}

TEST(Rng, DeriveSeedDependsOnNameAndRoot) {
  std::set<uint64_t> seeds;
  for (const char* name : {"plant.noise", "agent.1", "agent.2", "attacker", ""}) seeds.insert(derive_seed(7, name));
  EXPECT_EQ(seeds.size(), 5u);
  EXPECT_NE(derive_seed(7, "plant.noise"), derive_seed(8, "plant.noise"));
  EXPECT_EQ(derive_seed(7, "plant.noise"), derive_seed(7, "plant.noise"));
}

TEST(Rng, SameSeedSameSequenceCopiesAreIndependent) {
  Rng a(99), b(99);
  for (int i = 0; i < 100; ++i) ASSERT_EQ(a.next(), b.next());
  Rng c = a;
  const uint64_t va = a.next();
  EXPECT_EQ(c.next(), va);
}

TEST(Rng, UniformAndNormalMoments) {
  Rng r(2024);
  const int n = 200000;
  double su = 0, su2 = 0, sn = 0, sn2 = 0;
  double umin = 1, umax = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    su += u;
    su2 += u * u;
    const double g = r.normal();
    ASSERT_TRUE(std::isfinite(g));
    sn += g;
    sn2 += g * g;
  }
  EXPECT_NEAR(su / n, 0.5, 0.005);
  EXPECT_NEAR(su2 / n - (su / n) * (su / n), 1.0 / 12.0, 0.002);
  EXPECT_NEAR(sn / n, 0.0, 0.01);
  EXPECT_NEAR(sn2 / n, 1.0, 0.015);
  EXPECT_LT(umin, 1e-3);
  EXPECT_GT(umax, 1 - 1e-3);
  for (int i = 0; i < 1000; ++i) {
    const double v = r.uniform(-2.0, 3.0);
    ASSERT_GE(v, -2.0);
    ASSERT_LT(v, 3.0);
  }
}

}  // namespace
}  // namespace resbed
