// SPDX-License-Identifier: BSD-3-Clause
#include "itaoGPUProbe.h"

#include "itaoVisibility.h"

#include <glob.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <iterator>
#include <memory>
#include <vector>

namespace itao
{
namespace
{

std::string Lower(std::string s)
{
  for (char& c : s)
  {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return s;
}

/**
 * Renders one triangle that covers the middle of a 16x16 image; true when
 * the middle pixel shows it (id 1) and a corner shows the background (0).
 */
bool RendersATriangle(VisibilityBackend& backend, std::string& why)
{
  Scene scene;
  scene.Points = { -0.9f, -0.9f, 0.0f, 0.9f, -0.9f, 0.0f, 0.0f, 0.9f, 0.0f };
  scene.Triangles = { 0, 1, 2 };
  std::string error;
  Camera cam; // at +Z, looking at the origin
  cam.Resolution = 16;
  std::vector<uint32_t> image(static_cast<std::size_t>(cam.Resolution) * cam.Resolution, 7u);
  if (!backend.SetScene(scene, false, error) || !backend.Render(cam, image.data(), error))
  {
    why = "the EGL backend cannot render (" + error + ")";
    return false;
  }
  const uint32_t middle = image[8 * 16 + 8];
  const uint32_t corner = image[15 * 16 + 0];
  if (middle != 1u || corner != 0u)
  {
    why = "the EGL backend rendered a wrong test image (middle " + std::to_string(middle) +
      ", corner " + std::to_string(corner) + ")";
    return false;
  }
  return true;
}

/// Whether `pattern` (a glob) matches anything.
bool Matches(const std::string& pattern)
{
  glob_t found;
  const bool any = glob(pattern.c_str(), 0, nullptr, &found) == 0 && found.gl_pathc > 0;
  globfree(&found);
  return any;
}

} // namespace

bool HasGPUDeviceNode(const std::string& devRoot)
{
  for (const char* node : { "/dri/renderD*", "/dri/card*", "/nvidia[0-9]*", "/dxg" })
  {
    if (Matches(devRoot + node))
    {
      return true;
    }
  }
  return false;
}

bool IsSoftwareRenderer(const std::string& glRenderer)
{
  const std::string r = Lower(glRenderer);
  if (r.find_first_not_of(" \t") == std::string::npos)
  {
    return true;
  }
  static const char* const software[] = { "llvmpipe", "softpipe", "swrast", "software",
    "lavapipe", "swiftshader", "microsoft basic render", "gdi generic" };
  return std::any_of(std::begin(software), std::end(software),
    [&r](const char* name) { return r.find(name) != std::string::npos; });
}

std::string RendererFromDescription(const std::string& description)
{
  const std::string key = "GL_RENDERER ";
  const std::size_t start = description.find(key);
  if (start == std::string::npos)
  {
    return std::string();
  }
  const std::size_t from = start + key.size();
  const std::size_t end = description.find(", GL_VERSION", from);
  return description.substr(from, end == std::string::npos ? std::string::npos : end - from);
}

GPUProbeResult ProbeGPU()
{
  if (!HasGPUDeviceNode())
  {
    GPUProbeResult result;
    result.Why = "no GPU device node (/dev/dri/renderD*, /dev/dri/card*, /dev/nvidia*, /dev/dxg)";
    return result;
  }
  return ProbeEGL();
}

GPUProbeResult ProbeEGL()
{
  GPUProbeResult result;
  std::string error;
  std::unique_ptr<VisibilityBackend> backend = CreateEGLBackend(error);
  if (!backend)
  {
    result.Why = "no EGL backend (" + error + ")";
    return result;
  }
  result.Renderer = RendererFromDescription(backend->GetDescription());
  if (IsSoftwareRenderer(result.Renderer))
  {
    result.Why = "the EGL backend renders on a software rasteriser (GL_RENDERER " +
      (result.Renderer.empty() ? std::string("unknown") : result.Renderer) + ")";
    return result;
  }
  result.HardwareGPU = RendersATriangle(*backend, result.Why);
  return result;
}

const GPUProbeResult& CachedGPUProbe()
{
  static const GPUProbeResult probed = ProbeGPU();
  return probed;
}

} // namespace itao
