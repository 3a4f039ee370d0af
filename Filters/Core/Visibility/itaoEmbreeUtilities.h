// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoEmbreeUtilities.h
 * @brief Small helpers shared by the code that uses Embree 3 (internal to Core).
 */
#ifndef itaoEmbreeUtilities_h
#define itaoEmbreeUtilities_h

#include <embree3/rtcore.h>

#include <pmmintrin.h>
#include <xmmintrin.h>

#include <string>

namespace itao
{

/// Words for an Embree error code.
inline std::string EmbreeErrorName(RTCError code)
{
  switch (code)
  {
    case RTC_ERROR_NONE:
      return "no error";
    case RTC_ERROR_INVALID_ARGUMENT:
      return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION:
      return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY:
      return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU:
      return "unsupported CPU";
    case RTC_ERROR_CANCELLED:
      return "cancelled";
    default:
      return "unknown error";
  }
}

/// Sets flush-to-zero and denormals-are-zero for the calling thread (Embree's
/// recommendation for tracing speed) and restores the old mode on destruction.
class ScopedDenormalsOff
{
public:
  ScopedDenormalsOff()
    : Saved(_mm_getcsr())
  {
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
  }
  ~ScopedDenormalsOff() { _mm_setcsr(this->Saved); }
  ScopedDenormalsOff(const ScopedDenormalsOff&) = delete;
  ScopedDenormalsOff& operator=(const ScopedDenormalsOff&) = delete;

private:
  unsigned int Saved;
};

} // namespace itao

#endif
