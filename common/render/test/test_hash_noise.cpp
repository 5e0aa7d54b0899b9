// Counter-based random numbers: distribution, determinism, independence of neighbours.
#include <gtest/gtest.h>

#include <cmath>

#include "dsaa/render/hash_noise.hpp"

using namespace dsaa::render;

TEST(HashNoise, UniformAndGaussianMoments) {
  constexpr int n = 200000;
  double su = 0, su2 = 0, sg = 0, sg2 = 0, sg4 = 0, corr = 0;
  double prev = 0;
  for (int i = 0; i < n; ++i) {
    const double u = hash_uniform(hash64(7, 3, i));
    ASSERT_GT(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u, su2 += u * u;
    const double g = hash_gaussian(hash64(7, 4, i));
    sg += g, sg2 += g * g, sg4 += g * g * g * g;
    corr += g * prev;
    prev = g;
  }
  EXPECT_NEAR(su / n, 0.5, 0.003);
  EXPECT_NEAR(su2 / n - 0.25, 1.0 / 12.0, 0.002);
  EXPECT_NEAR(sg / n, 0.0, 0.01);
  EXPECT_NEAR(sg2 / n, 1.0, 0.01);
  EXPECT_NEAR(sg4 / n, 3.0, 0.06);  // normal kurtosis
  EXPECT_NEAR(corr / n, 0.0, 0.01);  // neighbouring pixel indices are uncorrelated
}

TEST(HashNoise, DeterministicAndSeedSensitive) {
  EXPECT_EQ(hash64(1, 2, 3, 4), hash64(1, 2, 3, 4));
  EXPECT_NE(hash64(1, 2, 3, 4), hash64(2, 2, 3, 4));
  EXPECT_NE(hash64(1, 2, 3, 4), hash64(1, 2, 4, 3));
  EXPECT_EQ(fbm3(5, 0.3, 1.7, -2.2, 4), fbm3(5, 0.3, 1.7, -2.2, 4));
  EXPECT_NE(fbm3(5, 0.3, 1.7, -2.2, 4), fbm3(6, 0.3, 1.7, -2.2, 4));
}

TEST(HashNoise, ValueNoiseInterpolatesLattice) {
  // At lattice points the noise equals the lattice value; it stays in [-1, 1] and is continuous.
  EXPECT_DOUBLE_EQ(value_noise3(9, 2, -3, 5), lattice_value(9, 2, -3, 5));
  double maxjump = 0;
  for (int i = 0; i < 2000; ++i) {
    const double x = -5 + i * 0.005;
    const double a = value_noise3(9, x, 0.37, 1.1), b = value_noise3(9, x + 1e-6, 0.37, 1.1);
    ASSERT_LE(std::abs(a), 1.0);
    maxjump = std::max(maxjump, std::abs(a - b));
    ASSERT_LE(std::abs(fbm3(9, x, 0.2, 0.4, 5)), 1.0);
  }
  EXPECT_LT(maxjump, 1e-4);
}

TEST(HashNoise, LatticeCacheGivesTheSameNumbers) {
  // Walks that stay in a cell, step one cell along one axis, or jump: the cached evaluation is
  // the uncached one to the bit.
  LatticeCache caches[5];
  uint64_t h = 17;
  double x = 0.3, y = -2.7, z = 11.1;
  for (int n = 0; n < 20000; ++n) {
    h = mix64(h);
    const double step = (h & 3) == 0 ? 3.7 : (h & 3) == 1 ? 0.9 : 0.05;
    x += step * (hash_uniform(h) - 0.5);
    y += step * (hash_uniform(mix64(h + 1)) - 0.5);
    z += step * (hash_uniform(mix64(h + 2)) - 0.5);
    const uint64_t seed = (h >> 60) == 0 ? 99 : 98;  // an occasional other layer
    ASSERT_EQ(fbm3(seed, x, y, z, 5, caches), fbm3(seed, x, y, z, 5)) << n;
  }
}
