// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoMath.h
 * @brief Vectorised array maths of the channel sums (VTK-free).
 */
#ifndef itaoMath_h
#define itaoMath_h

#include <cstddef>

#if defined(__GNUC__) || defined(__clang__)
#define ITAO_ALWAYS_INLINE __attribute__((always_inline))
#else
#define ITAO_ALWAYS_INLINE
#endif
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define ITAO_HAVE_AVX2_DISPATCH 1
#else
#define ITAO_HAVE_AVX2_DISPATCH 0
#endif

namespace itao
{

/**
 * y[i] = log2(x[i]) for n values, vectorised (four doubles per AVX2
 * instruction where the CPU has it, chosen at run time; the same bits either
 * way). Positive normal inputs are within 4 ulp of std::log2 (in practice
 * 1-2); zero, negative, subnormal, infinite and NaN inputs go through
 * std::log2. `y` may be `x`.
 */
void Log2(const double* x, double* y, std::size_t n);

/**
 * Whether the vectorised loops (Log2, the analytic area estimator) may use
 * AVX2: true when the CPU has it (x86-64 builds with GCC or Clang) and it has
 * not been turned off with SetAVX2Allowed(false). Both code paths give the
 * same bits; the switch is there so that tests can check that.
 */
bool UseAVX2();

/// Allows (default) or forbids the AVX2 code paths; returns the previous setting.
bool SetAVX2Allowed(bool allowed);

/**
 * Whether the loops may use AVX-512: true when UseAVX2() and the CPU has
 * AVX-512 F, VL, BW and DQ, unless turned off with SetAVX512Allowed(false).
 * What AVX-512 adds is mask registers and 32 vector registers, and on some
 * CPUs 512-bit vectors (UseWideVectors). The same bits as the other paths:
 * the files that hold the loops are compiled with -ffp-contract=off, so no
 * multiply-add is fused.
 *
 * The environment variable ITAO_VECTOR_ISA, read once, chooses the path for
 * the whole process, e.g. to compare them: sse2, avx2, avx512 (256-bit
 * vectors) or avx512-wide (512-bit vectors); unset or anything else: the
 * widest the CPU has, at the width UseWideVectors gives.
 */
bool UseAVX512();

/// Allows (default) or forbids the AVX-512 code paths; returns the previous setting.
bool SetAVX512Allowed(bool allowed);

/**
 * Whether the AVX-512 path (UseAVX512) uses 512-bit vectors instead of
 * 256-bit ones. By default only on CPUs that execute them at full width
 * without lowering their clock: AMD's family 1Ah (Zen 5) and later, where
 * they made the filter 4-15 % faster from 69k to 2M triangles (medians) and
 * its steps over the cells 15-25 % (Testing/Benchmarks/RESULTS.md).
 * Elsewhere 256 bits: on the Xeon (Skylake family) of RESULTS.md 512-bit
 * vectors made the block marking slower, and Zen 4 splits them in two. The
 * same bits either way.
 */
bool UseWideVectors();

/**
 * Forces 512-bit vectors on (1) or off (0) on the AVX-512 path of any CPU
 * that has it, or gives the choice back to the CPU's default (-1); returns
 * the previous setting. For tests and benchmarks.
 */
int SetWideVectors(int mode);

namespace detail
{
template <typename Kernel, typename... Args>
void RunBaseline(const Args&... args)
{
  Kernel::Run(args...);
}
#if ITAO_HAVE_AVX2_DISPATCH
template <typename Kernel, typename... Args>
__attribute__((target("avx2"))) void RunAVX2(const Args&... args)
{
  Kernel::Run(args...);
}
#if defined(__clang__)
// Clang chooses its vector width itself; both clones are the same there.
#define ITAO_AVX512_TARGET "avx512f,avx512vl,avx512bw,avx512dq"
#define ITAO_AVX512_WIDE_TARGET "avx512f,avx512vl,avx512bw,avx512dq"
#else
// GCC's generic tuning would use 512-bit vectors in both.
#define ITAO_AVX512_TARGET "avx512f,avx512vl,avx512bw,avx512dq,prefer-vector-width=256"
#define ITAO_AVX512_WIDE_TARGET "avx512f,avx512vl,avx512bw,avx512dq,prefer-vector-width=512"
#endif
template <typename Kernel, typename... Args>
__attribute__((target(ITAO_AVX512_TARGET))) void RunAVX512(const Args&... args)
{
  Kernel::Run(args...);
}
template <typename Kernel, typename... Args>
__attribute__((target(ITAO_AVX512_WIDE_TARGET))) void RunAVX512Wide(const Args&... args)
{
  Kernel::Run(args...);
}
#endif
} // namespace detail

/**
 * Kernel::Run(args...), a loop declared ITAO_ALWAYS_INLINE, compiled for
 * AVX-512 when UseAVX512() (with 512-bit vectors when UseWideVectors()), for
 * AVX2 when UseAVX2() (eight floats or four doubles per instruction) and for
 * the baseline otherwise. Only the
 * instructions differ (no FMA, the same order of operations), so all give the
 * same bits.
 */
template <typename Kernel, typename... Args>
void RunVectorised(const Args&... args)
{
#if ITAO_HAVE_AVX2_DISPATCH
  if (UseAVX512())
  {
    if (UseWideVectors())
    {
      detail::RunAVX512Wide<Kernel>(args...);
    }
    else
    {
      detail::RunAVX512<Kernel>(args...);
    }
    return;
  }
  if (UseAVX2())
  {
    detail::RunAVX2<Kernel>(args...);
    return;
  }
#endif
  detail::RunBaseline<Kernel>(args...);
}

} // namespace itao

#endif
