// Counter-based random numbers and procedural noise for the scene renderer.
//
// Every random value is a pure function of its coordinates (seed, frame, pixel index, ...), never
// of a sequential generator's state, so any window of a frame renders exactly the pixels the full
// frame would (render_window) and a frame can be re-rendered bit-identically in any order.
#pragma once

#include <cmath>
#include <cstdint>

namespace dsaa::render {

/// SplitMix64 finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mixer with full avalanche.
inline uint64_t mix64(uint64_t z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// Hash of up to four 64-bit words (chained SplitMix64).
inline uint64_t hash64(uint64_t a, uint64_t b = 0, uint64_t c = 0, uint64_t d = 0) {
  return mix64(mix64(mix64(mix64(a) ^ b) ^ c) ^ d);
}

/// Uniform in (0, 1) from the top 53 bits of a hash; never exactly 0 or 1.
inline double hash_uniform(uint64_t h) { return ((h >> 11) + 0.5) * (1.0 / 9007199254740992.0); }

/// Standard normal from one hash (Box-Muller on two 32-bit halves; cosine branch).
inline double hash_gaussian(uint64_t h) {
  const double u1 = ((h >> 32) + 0.5) * (1.0 / 4294967296.0);
  const double u2 = ((h & 0xFFFFFFFFULL) + 0.5) * (1.0 / 4294967296.0);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

/// Lattice value in [-1, 1] at integer point (i, j, k) of noise layer `seed`.
/// One SplitMix64 round of a key built from the three coordinates times large odd constants.
inline double lattice_value(uint64_t seed, int64_t i, int64_t j, int64_t k) {
  const uint64_t key = seed ^ (static_cast<uint64_t>(i) * 0x8CB92BA72F3D8DD7ULL) ^
                       (static_cast<uint64_t>(j) * 0xD6E8FEB86659FD93ULL) ^
                       (static_cast<uint64_t>(k) * 0xA0761D6478BD642FULL);
  return 2.0 * hash_uniform(mix64(key)) - 1.0;
}

/// The eight lattice values of the last cell value_noise3 sampled, kept between calls: samples
/// close together (a row of texture nodes) mostly fall in the same cell, and the values are the
/// same numbers whether hashed again or remembered.
struct LatticeCache {
  bool valid = false;
  uint64_t seed = 0;
  int64_t i = 0, j = 0, k = 0;
  double c[8] = {};
};

/// 3-D value noise in [-1, 1], C1-continuous (quintic fade), trilinear over the lattice.
/// `cache` (optional) remembers the cell's lattice values; the result does not depend on it.
inline double value_noise3(uint64_t seed, double x, double y, double z, LatticeCache* cache = nullptr) {
  const double fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
  const auto i = static_cast<int64_t>(fx), j = static_cast<int64_t>(fy), k = static_cast<int64_t>(fz);
  const double tx = x - fx, ty = y - fy, tz = z - fz;
  auto fade = [](double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); };
  const double sx = fade(tx), sy = fade(ty), sz = fade(tz);
  auto lerp = [](double a, double b, double t) { return a + (b - a) * t; };
  LatticeCache local;
  LatticeCache& L = cache ? *cache : local;
  if (!(L.valid && L.seed == seed && L.i == i && L.j == j && L.k == k)) {
    // Corner b = dx + 2 dy + 4 dz. After a step of one cell along one axis the corners of the
    // shared face are the old ones of the opposite side (the same hashes); only the new face is
    // hashed.
    const int64_t d[3] = {i - L.i, j - L.j, k - L.k};
    int axis = -1;
    if (L.valid && L.seed == seed)
      for (int a = 0; a < 3; ++a)
        if ((d[a] == 1 || d[a] == -1) && d[(a + 1) % 3] == 0 && d[(a + 2) % 3] == 0) axis = a;
    const int kept = axis >= 0 && d[axis] == 1 ? 0 : 1;  // side (along axis) of the shared face
    if (axis >= 0)
      for (int b = 0; b < 8; ++b)
        if (((b >> axis) & 1) == kept) L.c[b] = L.c[b ^ (1 << axis)];  // the other side: not written here
    for (int b = 0; b < 8; ++b)
      if (axis < 0 || ((b >> axis) & 1) != kept)
        L.c[b] = lattice_value(seed, i + (b & 1), j + ((b >> 1) & 1), k + ((b >> 2) & 1));
    L.valid = true, L.seed = seed, L.i = i, L.j = j, L.k = k;
  }
  const double* c = L.c;
  return lerp(lerp(lerp(c[0], c[1], sx), lerp(c[2], c[3], sx), sy),
              lerp(lerp(c[4], c[5], sx), lerp(c[6], c[7], sx), sy), sz);
}

/// Fractal sum of `octaves` value-noise layers (lacunarity 2, gain 0.5), normalised so the
/// weights sum to 1; the result lies in [-1, 1]. `caches` (optional): one LatticeCache per octave.
inline double fbm3(uint64_t seed, double x, double y, double z, int octaves, LatticeCache* caches = nullptr) {
  double sum = 0, amp = 1, norm = 0, f = 1;
  for (int o = 0; o < octaves; ++o) {
    sum += amp * value_noise3(seed + 0x632BE59BD9B4E019ULL * static_cast<uint64_t>(o + 1),
                              x * f, y * f, z * f, caches ? caches + o : nullptr);
    norm += amp;
    amp *= 0.5;
    f *= 2.0;
  }
  return sum / norm;
}

}  // namespace dsaa::render
