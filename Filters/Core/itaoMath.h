// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoMath.h
 * @brief Vectorised array maths of the channel sums (VTK-free).
 */
#ifndef itaoMath_h
#define itaoMath_h

#include <cstddef>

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

} // namespace itao

#endif
