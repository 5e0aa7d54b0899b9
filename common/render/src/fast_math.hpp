// Branch-free single-precision elementary functions for the renderer's row loops.
//
// The libm functions are calls the compiler cannot vectorise; these are plain arithmetic and
// selects, so a loop over a row that uses them compiles to SIMD code. Same results in the
// vectorised body and the scalar remainder of a loop (IEEE add/mul/div/sqrt only, no FMA
// assumed), so a pixel's value does not depend on where a row or window starts.
// Polynomials: Cephes (S. L. Moshier), single precision. Accuracy (test_render_fast_math):
// exp, log relative 2e-7; cos_2pi absolute 2e-7; atan2 absolute 2e-7 rad.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

#include "dsaa/render/hash_noise.hpp"

namespace dsaa::render::fast {

inline float from_bits(uint32_t b) {
  float f;
  std::memcpy(&f, &b, sizeof f);
  return f;
}
inline uint32_t to_bits(float f) {
  uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}

/// x clamped to [lo, hi], two ordered selects (a nested ?: compiles to an unordered compare
/// the SSE2 vectoriser does not have).
inline float clamp(float x, float lo, float hi) {
  x = x < lo ? lo : x;
  return x > hi ? hi : x;
}

/// floor for |x| < 2^31 (vectorisable without SSE4.1 round instructions).
inline float floor_small(float x) {
  const float t = static_cast<float>(static_cast<int32_t>(x));
  return t > x ? t - 1.0f : t;
}

/// e^x; x clamped to [-87.3, 88.7] (e^-87.3 ~ 1.2e-38 stands for 0).
inline float exp(float x) {
  x = clamp(x, -87.3f, 88.7f);
  const float n = floor_small(x * 1.44269504088896341f + 0.5f);
  x = x - n * 0.693359375f - n * -2.12194440e-4f;
  const float z = x * x;
  float y = 1.9875691500e-4f;
  y = y * x + 1.3981999507e-3f;
  y = y * x + 8.3334519073e-3f;
  y = y * x + 4.1665795894e-2f;
  y = y * x + 1.6666665459e-1f;
  y = y * x + 5.0000001201e-1f;
  y = y * z + x + 1.0f;
  return y * from_bits(static_cast<uint32_t>(static_cast<int32_t>(n) + 127) << 23);
}

/// Natural logarithm of a normal positive float (x >= 1.2e-38).
inline float log(float x) {
  const uint32_t b = to_bits(x);
  float e = static_cast<float>(static_cast<int32_t>(b >> 23) - 126);
  float m = from_bits((b & 0x007FFFFFu) | 0x3F000000u);  // [0.5, 1)
  const bool small = m < 0.707106781186547524f;
  e = small ? e - 1.0f : e;
  m = small ? m + m - 1.0f : m - 1.0f;
  const float z = m * m;
  float y = 7.0376836292e-2f;
  y = y * m - 1.1514610310e-1f;
  y = y * m + 1.1676998740e-1f;
  y = y * m - 1.2420140846e-1f;
  y = y * m + 1.4249322787e-1f;
  y = y * m - 1.6668057665e-1f;
  y = y * m + 2.0000714765e-1f;
  y = y * m - 2.4999993993e-1f;
  y = y * m + 3.3333331174e-1f;
  y = y * m * z;
  y = y + e * -2.12194440e-4f;
  y = y - 0.5f * z;
  return m + y + e * 0.693359375f;
}

/// cos(2 pi t) for t in [0, 1].
inline float cos_2pi(float t) {
  const float q = floor_small(4.0f * t + 0.5f);      // nearest quarter turn, 0..4
  const float r = (4.0f * t - q) * 1.57079632679489662f;  // [-pi/4, pi/4]
  const float z = r * r;
  const float c = ((2.443315711809948e-5f * z - 1.388731625493765e-3f) * z + 4.166664568298827e-2f) * z * z -
                  0.5f * z + 1.0f;
  const float s = ((-1.9515295891e-4f * z + 8.3321608736e-3f) * z - 1.6666654611e-1f) * z * r + r;
  const int32_t k = static_cast<int32_t>(q) & 3;
  // cos(k pi/2 + r): k = 0 cos r, 1 -sin r, 2 -cos r, 3 sin r
  const float v = (k & 1) ? s : c;
  return (k == 1 || k == 2) ? -v : v;
}

/// atan2(y, x) for y >= 0 (result in [0, pi]); atan2(0, 0) = 0.
inline float atan2_upper(float y, float x) {
  const float ax = x < 0 ? -x : x;
  const float hi = y > ax ? y : ax, lo = y > ax ? ax : y;
  const float a = lo / (hi > 0 ? hi : 1.0f);  // [0, 1]
  const bool big = a > 0.414213562373095f;    // tan(pi/8)
  const float reduced = (a - 1.0f) / (a + 1.0f);
  const float t = big ? reduced : a;
  const float z = t * t;
  float p = ((8.05374449538e-2f * z - 1.38776856032e-1f) * z + 1.99777106478e-1f) * z - 3.33329491539e-1f;
  float r = p * z * t + t;
  r = big ? r + 0.785398163397448310f : r;
  r = y > ax ? 1.57079632679489662f - r : r;
  return x < 0 ? 3.14159265358979324f - r : r;
}

/// 32-bit integer mixer (C. Wellons' "lowbias32"): a bijection with full avalanche.
inline uint32_t mix32(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7FEB352Du;
  x ^= x >> 15;
  x *= 0x846CA68Bu;
  x ^= x >> 16;
  return x;
}

/// Keys of one frame's sensor noise: three 32-bit words of a 64-bit hash of (seed, frame).
struct NoiseKey {
  uint32_t a = 0, b = 0, c = 0;
};
inline NoiseKey noise_key(uint64_t frame_hash) {
  return {static_cast<uint32_t>(frame_hash), static_cast<uint32_t>(frame_hash >> 32),
          static_cast<uint32_t>(mix64(frame_hash))};
}

/// cos and sin of 2 pi t for t in [0, 1] (one range reduction, the two polynomials of cos_2pi).
inline void sincos_2pi(float t, float& c_out, float& s_out) {
  const float q = floor_small(4.0f * t + 0.5f);
  const float r = (4.0f * t - q) * 1.57079632679489662f;
  const float z = r * r;
  const float c = ((2.443315711809948e-5f * z - 1.388731625493765e-3f) * z + 4.166664568298827e-2f) * z * z -
                  0.5f * z + 1.0f;
  const float s = ((-1.9515295891e-4f * z + 8.3321608736e-3f) * z - 1.6666654611e-1f) * z * r + r;
  const int32_t k = static_cast<int32_t>(q) & 3;
  // angle k pi/2 + r: cos = (c, -s, -c, s), sin = (s, c, -s, -c) for k = 0..3
  const float cv = (k & 1) ? s : c, sv = (k & 1) ? c : s;
  c_out = (k == 1 || k == 2) ? -cv : cv;
  s_out = (k >= 2) ? -sv : sv;
}

/// Standard normal deviates of the full-frame pixels 2m and 2m + 1 of the frame of `k`:
/// Box-Muller (cosine and sine) on two 32-bit words of a counter hash of the pair index m.
/// u1 has 31 bits, so |z| <= sqrt(-2 ln(2^-32)) = 6.66 (as the 32-bit halves of the SplitMix64
/// it replaced).
inline void pair_gaussians(NoiseKey k, uint32_t m, float& z_even, float& z_odd) {
  const uint32_t h1 = mix32(mix32(m ^ k.a) ^ k.b);
  const uint32_t h2 = mix32(h1 ^ k.c);
  const float u1 = (static_cast<float>(static_cast<int32_t>(h1 >> 1)) + 0.5f) * 4.656612873077393e-10f;  // (0, 1]
  const float u2 = static_cast<float>(static_cast<int32_t>(h2 >> 8)) * 5.9604644775390625e-8f;           // [0, 1)
  const float r = std::sqrt(-2.0f * log(u1));
  float c, s;
  sincos_2pi(u2, c, s);
  z_even = r * c;
  z_odd = r * s;
}

/// The deviate of one pixel (what the renderer's row kernel computes a pair at a time).
inline float pixel_gaussian(NoiseKey k, uint32_t pix) {
  float a, b;
  pair_gaussians(k, pix >> 1, a, b);
  return (pix & 1) ? b : a;
}

}  // namespace dsaa::render::fast
