// The engine on the Embree backend (one thread), without VTK: for the core tests.
#ifndef ITAOTestEngine_h
#define ITAOTestEngine_h

#include "itaoEngine.h"
#include "itaoVisibility.h"

#include <gtest/gtest.h>

#include <string>

namespace itaotest
{

/// RunEngine(in, opt) with one Embree backend; a failure is a test failure.
inline itao::Result RunEngine(const itao::SurfaceInput& in, const itao::Options& opt)
{
  std::string error;
  auto backend = itao::CreateEmbreeBackend(1, error);
  EXPECT_TRUE(backend) << error;
  itao::Result r;
  itao::EngineServices services;
  services.Primary = backend.get();
  EXPECT_TRUE(itao::RunEngine(in, opt, services, r, error)) << error;
  return r;
}

} // namespace itaotest

#endif
