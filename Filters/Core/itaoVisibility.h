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

#include <memory>
#include <string>

namespace itao
{

class VisibilityBackend
{
public:
  virtual ~VisibilityBackend() = default;

  /// Short name ("OSMesa", "Embree").
  virtual const char* GetName() const = 0;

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
 * Embree 3 ray-casting backend: one primary ray through each pixel centre.
 * `numberOfThreads` 0 uses every hardware thread.
 */
std::unique_ptr<VisibilityBackend> CreateEmbreeBackend(int numberOfThreads, std::string& error);

} // namespace itao

#endif
