// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoVisibility.h
 * @brief The interface of a visibility backend: turn a camera into an id image.
 *
 * A backend is created once per filter execution, given the scene once
 * (`SetScene`), then asked for one id image per viewpoint (`Render`). The
 * conventions of the id image are in itaoTypes.h. Backends are not required to
 * be thread-safe: one backend object serves one caller thread at a time, but
 * two backend objects must work concurrently.
 */
#ifndef itaoVisibility_h
#define itaoVisibility_h

#include "itaoTypes.h"

#include <functional>
#include <memory>
#include <string>

namespace itao
{

class VisibilityBackend
{
public:
  virtual ~VisibilityBackend() = default;

  /// Short name ("OSMesa", "Embree", "EGL").
  virtual const char* GetName() const = 0;

  /**
   * What the backend runs on, in words (for GL backends the library, display
   * or device and GL_RENDERER); by default the name.
   */
  virtual std::string GetDescription() const { return this->GetName(); }

  /**
   * Uploads the scene (the object keeps no reference to `scene` afterwards).
   * With `cullBackFaces` back-facing triangles are invisible (the surface
   * behind them shows through). Returns false and fills `error` on failure.
   */
  virtual bool SetScene(const Scene& scene, bool cullBackFaces, std::string& error) = 0;

  /**
   * Renders the id image of `cam` into `image` (cam.Resolution^2 values).
   * Returns false and fills `error` on failure.
   */
  virtual bool Render(const Camera& cam, uint32_t* image, std::string& error) = 0;

  /// True when RenderWithDepth fills a depth image (the analytic area
  /// estimator then does not compute one from the id image).
  virtual bool ProvidesDepth() const { return false; }

  /**
   * Render, and when `depth` is not null also, per pixel showing a triangle,
   * the depth along Forward of the hit (measured from the eye, or from the
   * eye's plane for orthographic cameras), negated where the triangle faces
   * away from the ray. Background pixels of `depth` are undefined.
   * Backends without ProvidesDepth() fail when `depth` is not null.
   */
  virtual bool RenderWithDepth(
    const Camera& cam, uint32_t* image, float* depth, std::string& error)
  {
    if (depth)
    {
      error = std::string(this->GetName()) + ": no depth output";
      return false;
    }
    return this->Render(cam, image, error);
  }

  /**
   * True when the backend renders on threads of its own that keep every core
   * busy (Embree), and RenderWithDepthAndJob then runs the caller's job on
   * them. The engine then hands it the previous view's per-view work instead
   * of running that on a thread of its own, which would compete with the
   * rendering for the same cores.
   */
  virtual bool SharesThreads() const { return false; }

  /**
   * Side in pixels of the blocks of RenderWithDepthAndJob's `blocks` mask; 0
   * (the default) when the backend renders whole images only.
   */
  virtual int GetBlockSize() const { return 0; }

  /**
   * RenderWithDepth, with `job` (when not empty) run while the image renders:
   * as one task among the backend's own (SharesThreads), or by default on the
   * calling thread before rendering. `job` must not touch `image`, `depth` or
   * `blocks`; it runs in the caller's floating-point mode (flush-to-zero as
   * on the calling thread). It runs even when the rendering fails; what it
   * throws is rethrown here once the rendering has finished.
   *
   * `blocks`, when not null and GetBlockSize() = b > 0, holds one byte per
   * b x b block of the image (ceil(R / b) per row, rows from the bottom, as
   * the pixels): the pixels of the blocks that are 0 need not be rendered and
   * are background in `image` (their depth is undefined); the others are as
   * without the mask. Backends with no block size ignore it and render every
   * pixel.
   */
  virtual bool RenderWithDepthAndJob(const Camera& cam, uint32_t* image, float* depth,
    const std::function<void()>& job, const uint8_t* blocks, std::string& error)
  {
    (void)blocks;
    if (job)
    {
      job();
    }
    return this->RenderWithDepth(cam, image, depth, error);
  }
};

/**
 * OSMesa (software OpenGL 3.3 core) backend. libOSMesa is loaded at run time
 * with dlopen (name from the environment variable ITAO_OSMESA_LIBRARY if set,
 * else libOSMesa.so.8, libOSMesa.so.6, libOSMesa.so); all GL calls happen on a
 * thread owned by the backend. Returns nullptr and fills `error` (naming the
 * library and the Debian package) when OSMesa cannot be loaded or a GL 3.3
 * core context cannot be made.
 */
std::unique_ptr<VisibilityBackend> CreateOSMesaBackend(std::string& error);

/**
 * EGL backend: the OSMesa backend's GL 3.3 core renderer (the same code, so
 * the same ids on the same rasteriser) in a context with no window, made
 * current on a thread owned by the backend. libEGL is loaded at run time with
 * dlopen (ITAO_EGL_LIBRARY if set, else libEGL.so.1, libEGL.so); nothing links
 * libEGL or libGL. Displays are tried in this order, the first that gives a
 * GL 3.3 core context wins:
 *  1. the devices of EGL_EXT_device_enumeration + EGL_EXT_platform_device,
 *     NVIDIA GPUs first (device extension EGL_NV_device_cuda, driver name
 *     "nvidia", or PCI vendor 0x10de behind its DRM node), then other GPUs,
 *     then software devices (EGL_MESA_device_software: llvmpipe);
 *  2. EGL_MESA_platform_surfaceless (llvmpipe without any device);
 *  3. eglGetDisplay(EGL_DEFAULT_DISPLAY) (whatever EGL_PLATFORM selects).
 * ITAO_EGL_PLATFORM = device, surfaceless or default restricts this to one
 * step; ITAO_EGL_DEVICE = N (with device) to the N-th enumerated device. No
 * environment is needed on a headless machine, with or without a GPU. The
 * context is made current with no surface (EGL_KHR_surfaceless_context) or on
 * a 1x1 pbuffer. Returns nullptr and fills `error` (naming the library, the
 * Debian package and what failed at each display tried) on failure.
 */
std::unique_ptr<VisibilityBackend> CreateEGLBackend(std::string& error);

/**
 * Embree 3 ray-casting backend: one primary ray through each pixel centre.
 * `numberOfThreads` 0 uses every hardware thread.
 */
std::unique_ptr<VisibilityBackend> CreateEmbreeBackend(int numberOfThreads, std::string& error);

} // namespace itao

#endif
