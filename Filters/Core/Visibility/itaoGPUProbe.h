// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoGPUProbe.h
 * @brief Whether this process has a hardware GPU that the EGL backend can
 *        render on: what the Auto backend (itaoBackendFactory.h) decides by.
 *
 * The probe first looks for a GPU's device node under /dev (HasGPUDeviceNode:
 * without one no EGL driver can reach a GPU, and the probe stops there, at no
 * cost). It then creates the EGL backend (libEGL loaded at run time, its display
 * order as documented at CreateEGLBackend in itaoVisibility.h), renders one
 * triangle with it and reads its GL_RENDERER. The GPU counts as hardware when
 * the backend is created, the triangle shows where it must, and GL_RENDERER
 * names no software rasteriser (IsSoftwareRenderer). Anything else (no
 * libEGL, no display, no OpenGL 3.3 core context, Mesa's llvmpipe) is no
 * hardware GPU, never an error: the probe does not fail.
 */
#ifndef itaoGPUProbe_h
#define itaoGPUProbe_h

#include <string>

namespace itao
{

/// What the GPU probe found.
struct GPUProbeResult
{
  /// The EGL backend renders on a hardware GPU: Auto picks EGL.
  bool HardwareGPU = false;
  /// GL_RENDERER of the EGL backend; empty when no backend was created.
  std::string Renderer;
  /// Why there is no hardware GPU, in words; empty when there is one.
  std::string Why;
};

/**
 * True when `glRenderer` (a GL_RENDERER string) names a software rasteriser:
 * it is empty or contains, case insensitive, "llvmpipe", "softpipe",
 * "swrast", "software", "lavapipe", "swiftshader", "Microsoft Basic Render"
 * or "GDI Generic". Any other string is taken for a hardware GPU
 * ("NVIDIA H100 80GB HBM3/PCIe/SSE2", "AMD Radeon ...", "Mesa Intel(R) ...").
 */
bool IsSoftwareRenderer(const std::string& glRenderer);

/**
 * The GL_RENDERER in the description of a GL backend
 * (VisibilityBackend::GetDescription: "...; GL_RENDERER <name>, GL_VERSION
 * ..."); empty when the description holds none.
 */
std::string RendererFromDescription(const std::string& description);

/**
 * True when `devRoot` (normally "/dev") holds a GPU's device node: a DRM node
 * (dri/renderD*, dri/card*), an NVIDIA device (nvidia0, nvidia1, ...) or
 * WSL's GPU (dxg).
 */
bool HasGPUDeviceNode(const std::string& devRoot = "/dev");

/**
 * The EGL part of the probe, whatever /dev holds: creates the EGL backend
 * (a fraction of a second), reads its GL_RENDERER and, when that is no
 * software rasteriser, renders the test triangle.
 */
GPUProbeResult ProbeEGL();

/// Probes now: no hardware GPU without a device node (HasGPUDeviceNode),
/// else ProbeEGL.
GPUProbeResult ProbeGPU();

/**
 * ProbeGPU's result, probed once per process (on the first call; later
 * calls, from any thread, return the same result).
 */
const GPUProbeResult& CachedGPUProbe();

} // namespace itao

#endif
