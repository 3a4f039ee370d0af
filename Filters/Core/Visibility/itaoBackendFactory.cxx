// SPDX-License-Identifier: BSD-3-Clause
#include "itaoBackendFactory.h"

#include "itaoGPUProbe.h"

#include <cctype>

namespace itao
{

bool BackendKindFromInt(int value, BackendKind& kind)
{
  switch (value)
  {
    case static_cast<int>(BackendKind::OSMesa):
      kind = BackendKind::OSMesa;
      return true;
    case static_cast<int>(BackendKind::Embree):
      kind = BackendKind::Embree;
      return true;
    case static_cast<int>(BackendKind::CrossCheck):
      kind = BackendKind::CrossCheck;
      return true;
    case static_cast<int>(BackendKind::EGL):
      kind = BackendKind::EGL;
      return true;
    case static_cast<int>(BackendKind::Auto):
      kind = BackendKind::Auto;
      return true;
    default:
      return false;
  }
}

const char* BackendKindName(BackendKind kind)
{
  switch (kind)
  {
    case BackendKind::OSMesa:
      return "OSMesa";
    case BackendKind::Embree:
      return "Embree";
    case BackendKind::CrossCheck:
      return "CrossCheck";
    case BackendKind::EGL:
      return "EGL";
    case BackendKind::Auto:
      return "Auto";
  }
  return "Unknown";
}

bool BackendKindFromName(const std::string& name, BackendKind& kind)
{
  auto lower = [](std::string s) {
    for (char& c : s)
    {
      c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
    return s;
  };
  const std::string wanted = lower(name);
  for (BackendKind k :
    { BackendKind::OSMesa, BackendKind::Embree, BackendKind::CrossCheck, BackendKind::EGL,
      BackendKind::Auto })
  {
    if (lower(BackendKindName(k)) == wanted)
    {
      kind = k;
      return true;
    }
  }
  return false;
}

BackendKind ResolveBackendKind(BackendKind kind)
{
  if (kind != BackendKind::Auto)
  {
    return kind;
  }
  return CachedGPUProbe().HardwareGPU ? BackendKind::EGL : BackendKind::Embree;
}

std::unique_ptr<VisibilityBackend> CreateBackend(
  BackendKind kind, int numberOfThreads, std::string& error)
{
  switch (ResolveBackendKind(kind))
  {
    case BackendKind::OSMesa:
      return CreateOSMesaBackend(error);
    case BackendKind::Embree:
      return CreateEmbreeBackend(numberOfThreads, error);
    case BackendKind::EGL:
      return CreateEGLBackend(error);
    case BackendKind::CrossCheck:
    case BackendKind::Auto:
      break;
  }
  error = "CrossCheck is two backends (CreateBackends)";
  return nullptr;
}

bool CreateBackends(
  BackendKind requested, int numberOfThreads, Backends& backends, std::vector<std::string>& errors)
{
  const BackendKind kind = ResolveBackendKind(requested);
  const bool osmesa = kind == BackendKind::OSMesa || kind == BackendKind::CrossCheck;
  const bool embree = kind == BackendKind::Embree || kind == BackendKind::CrossCheck;
  std::string error;
  if (osmesa)
  {
    backends.Primary = CreateOSMesaBackend(error);
    if (!backends.Primary)
    {
      errors.push_back("OSMesa backend unavailable: " + error +
        " (the Embree backend works without it: Backend = Embree).");
    }
  }
  if (kind == BackendKind::EGL)
  {
    backends.Primary = CreateEGLBackend(error);
    if (!backends.Primary)
    {
      errors.push_back(
        "EGL backend unavailable: " + error + " (the other backends work without it).");
    }
  }
  if (embree)
  {
    std::unique_ptr<VisibilityBackend>& slot = osmesa ? backends.Secondary : backends.Primary;
    error.clear();
    slot = CreateEmbreeBackend(numberOfThreads, error);
    if (!slot)
    {
      errors.push_back("Embree backend unavailable: " + error);
    }
  }
  return backends.Primary && (kind != BackendKind::CrossCheck || backends.Secondary);
}

} // namespace itao
