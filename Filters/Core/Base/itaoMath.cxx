// SPDX-License-Identifier: BSD-3-Clause
#include "itaoMath.h"

#include <cstdlib>
#include <string>

#include <algorithm>
#include <atomic>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#if ITAO_HAVE_AVX2_DISPATCH
#include <cpuid.h>
#endif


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
  /// y = log2(x) for the values it covers; *special = how many it does not
  /// (their y is undefined). x and y must not overlap.
  static ITAO_ALWAYS_INLINE inline void Run(
    const double* x, double* y, std::size_t n, std::size_t* special);
};

ITAO_ALWAYS_INLINE inline void Log2Kernel::Run(
  const double* __restrict x, double* __restrict y, std::size_t n, std::size_t* special)
{
  constexpr uint64_t MantissaMask = 0x000FFFFFFFFFFFFFull;
  constexpr uint64_t Sqrt2Mantissa = 0x6A09E667F3BCDull; // mantissa bits of sqrt(2)
  constexpr uint64_t Magic = 0x4330000000000000ull;      // 2^52 as a double
  constexpr double MagicBias = 4503599627370496.0 + 1023.0;
  constexpr double InvLn2 = 1.44269504088896340736;
  std::size_t uncovered = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    uncovered += !(x[i] >= DBL_MIN && x[i] <= DBL_MAX);
    // Signed 64-bit integers throughout (the values are positive): AVX2
    // compares those, not unsigned ones, so the loop vectorises.
    int64_t b;
    std::memcpy(&b, &x[i], sizeof b);
    const int64_t mantissa = b & static_cast<int64_t>(MantissaMask);
    const int64_t big = mantissa >= static_cast<int64_t>(Sqrt2Mantissa) ? 1 : 0;
    const int64_t mb = mantissa | ((1023 - big) << 52);
    double m;
    std::memcpy(&m, &mb, sizeof m);
    const int64_t eb = (((b >> 52) & 0x7FF) + big) | static_cast<int64_t>(Magic);
    double e;
    std::memcpy(&e, &eb, sizeof e);
    e -= MagicBias;
    const double s = (m - 1.0) / (m + 1.0);
    const double z = s * s;
    // p = sum_k z^k / (2k + 3), k = 0..10, in Estrin's scheme: a chain of
    // five operations rather than Horner's twenty-two, which kept the loop
    // waiting on latency (2.3 ns a value against 0.7 ns now).
    const double z2 = z * z, z4 = z2 * z2, z8 = z4 * z4;
    const double a0 = 1.0 / 3.0 + z * (1.0 / 5.0), a1 = 1.0 / 7.0 + z * (1.0 / 9.0);
    const double a2 = 1.0 / 11.0 + z * (1.0 / 13.0), a3 = 1.0 / 15.0 + z * (1.0 / 17.0);
    const double a4 = 1.0 / 19.0 + z * (1.0 / 21.0);
    const double b0 = a0 + z2 * a1, b1 = a2 + z2 * a3, b2 = a4 + z2 * (1.0 / 23.0);
    const double p = (b0 + z4 * b1) + z8 * b2;
    // ln m = 2 s + 2 s z p: the small correction added last
    const double s2 = 2.0 * s;
    const double lnm = s2 + s2 * (z * p);
    y[i] = e + lnm * InvLn2;
  }
  *special = uncovered;
}

std::atomic<bool> AVX2Allowed{ true };
std::atomic<bool> AVX512Allowed{ true };
std::atomic<int> WideVectors{ -1 };

/// ITAO_VECTOR_ISA, read once (UseAVX512).
const std::string& EnvironmentISA()
{
  static const std::string isa = [] {
    const char* v = std::getenv("ITAO_VECTOR_ISA");
    return std::string(v ? v : "");
  }();
  return isa;
}

/// The widest instruction set that ITAO_VECTOR_ISA allows: 0 (sse2), 1
/// (avx2) or 2 (avx512, avx512-wide, unset or anything else).
int EnvironmentISALimit()
{
  const std::string& isa = EnvironmentISA();
  return isa == "sse2" ? 0 : isa == "avx2" ? 1 : 2;
}

/// The vector width that ITAO_VECTOR_ISA sets: 0 (avx512: 256 bits), 1
/// (avx512-wide: 512 bits) or -1 (the CPU's default).
int EnvironmentWidth()
{
  const std::string& isa = EnvironmentISA();
  return isa == "avx512" ? 0 : isa == "avx512-wide" ? 1 : -1;
}

/// Whether the CPU runs 512-bit vectors at full width: AMD family 1Ah (Zen
/// 5) or later, from CPUID leaf 1 (base family 0Fh plus the extended one).
bool FullWidthAVX512()
{
#if ITAO_HAVE_AVX2_DISPATCH
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (!__get_cpuid(0, &a, &b, &c, &d))
  {
    return false;
  }
  const bool amd = b == 0x68747541u && d == 0x69746e65u && c == 0x444d4163u; // "AuthenticAMD"
  if (!amd || !__get_cpuid(1, &a, &b, &c, &d))
  {
    return false;
  }
  const unsigned base = (a >> 8) & 0xFu, extended = (a >> 20) & 0xFFu;
  return base == 0xFu && base + extended >= 0x1Au;
#else
  return false;
#endif
}
} // namespace

bool UseAVX2()
{
#if ITAO_HAVE_AVX2_DISPATCH
  static const bool has = __builtin_cpu_supports("avx2") && EnvironmentISALimit() >= 1;
  return has && AVX2Allowed.load(std::memory_order_relaxed);
#else
  return false;
#endif
}

bool SetAVX2Allowed(bool allowed)
{
  return AVX2Allowed.exchange(allowed);
}

bool UseAVX512()
{
#if ITAO_HAVE_AVX2_DISPATCH
  static const bool has = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
    __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq") && EnvironmentISALimit() >= 2;
  return has && UseAVX2() && AVX512Allowed.load(std::memory_order_relaxed);
#else
  return false;
#endif
}

bool SetAVX512Allowed(bool allowed)
{
  return AVX512Allowed.exchange(allowed);
}

bool UseWideVectors()
{
  static const bool byDefault =
    EnvironmentWidth() >= 0 ? EnvironmentWidth() == 1 : FullWidthAVX512();
  const int mode = WideVectors.load(std::memory_order_relaxed);
  return UseAVX512() && (mode >= 0 ? mode == 1 : byDefault);
}

int SetWideVectors(int mode)
{
  return WideVectors.exchange(mode < 0 ? -1 : (mode > 0 ? 1 : 0));
}

void Log2(const double* x, double* y, std::size_t n)
{
  if (x == y)
  {
    // In place: the values the bit arithmetic does not cover must be found
    // before they are overwritten, so through a buffer.
    double buffer[256];
    for (std::size_t i = 0; i < n; i += 256)
    {
      const std::size_t m = std::min<std::size_t>(256, n - i);
      Log2(x + i, buffer, m);
      std::memcpy(y + i, buffer, m * sizeof(double));
    }
    return;
  }
  std::size_t special = 0;
  RunVectorised<Log2Kernel>(x, y, n, &special);
  if (special)
  {
    // Zero, negative, subnormal, infinite, NaN: as std::log2 has them.
    for (std::size_t i = 0; i < n; ++i)
    {
      if (!(x[i] >= DBL_MIN && x[i] <= DBL_MAX))
      {
        y[i] = std::log2(x[i]);
      }
    }
  }
}

} // namespace itao
