// SPDX-License-Identifier: BSD-3-Clause
#include "itaoMath.h"

#include <atomic>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>


namespace itao
{

namespace
{
/**
 * x = m 2^e with m in [sqrt(1/2), sqrt(2)), from the bits (the exponent as a
 * double by the 2^52 trick, so that no int64 -> double conversion is
 * needed); ln m = 2 atanh(s) = 2 (s + s^3/3 + s^5/5 + ...) with
 * s = (m - 1) / (m + 1), |s| <= 0.1716: twelve terms reach 1e-19.
 * Integer compares only, so the loop vectorises.
 */
struct Log2Kernel
{
  static ITAO_ALWAYS_INLINE inline void Run(const double* x, double* y, std::size_t n);
};

ITAO_ALWAYS_INLINE inline void Log2Kernel::Run(const double* x, double* y, std::size_t n)
{
  constexpr uint64_t MantissaMask = 0x000FFFFFFFFFFFFFull;
  constexpr uint64_t Sqrt2Mantissa = 0x6A09E667F3BCDull; // mantissa bits of sqrt(2)
  constexpr uint64_t Magic = 0x4330000000000000ull;      // 2^52 as a double
  constexpr double MagicBias = 4503599627370496.0 + 1023.0;
  constexpr double InvLn2 = 1.44269504088896340736;
  for (std::size_t i = 0; i < n; ++i)
  {
    uint64_t b;
    std::memcpy(&b, &x[i], sizeof b);
    const uint64_t mantissa = b & MantissaMask;
    const uint64_t big = mantissa >= Sqrt2Mantissa ? 1u : 0u;
    const uint64_t mb = mantissa | ((1023u - big) << 52);
    double m;
    std::memcpy(&m, &mb, sizeof m);
    const uint64_t eb = (((b >> 52) & 0x7FFu) + big) | Magic;
    double e;
    std::memcpy(&e, &eb, sizeof e);
    e -= MagicBias;
    const double s = (m - 1.0) / (m + 1.0);
    const double z = s * s;
    double p = 1.0 / 23.0;
    p = p * z + 1.0 / 21.0;
    p = p * z + 1.0 / 19.0;
    p = p * z + 1.0 / 17.0;
    p = p * z + 1.0 / 15.0;
    p = p * z + 1.0 / 13.0;
    p = p * z + 1.0 / 11.0;
    p = p * z + 1.0 / 9.0;
    p = p * z + 1.0 / 7.0;
    p = p * z + 1.0 / 5.0;
    p = p * z + 1.0 / 3.0;
    // ln m = 2 s + 2 s z p: the small correction added last
    const double s2 = 2.0 * s;
    const double lnm = s2 + s2 * (z * p);
    y[i] = e + lnm * InvLn2;
  }
}

std::atomic<bool> AVX2Allowed{ true };
} // namespace

bool UseAVX2()
{
#if ITAO_HAVE_AVX2_DISPATCH
  static const bool has = __builtin_cpu_supports("avx2");
  return has && AVX2Allowed.load(std::memory_order_relaxed);
#else
  return false;
#endif
}

bool SetAVX2Allowed(bool allowed)
{
  return AVX2Allowed.exchange(allowed);
}

void Log2(const double* x, double* y, std::size_t n)
{
  // The values the bit arithmetic does not cover, kept aside (y may be x).
  std::size_t special = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    special += !(x[i] >= DBL_MIN && x[i] <= DBL_MAX);
  }
  if (special)
  {
    for (std::size_t i = 0; i < n; ++i)
    {
      y[i] = std::log2(x[i]);
    }
    return;
  }
  RunVectorised<Log2Kernel>(x, y, n);
}

} // namespace itao
