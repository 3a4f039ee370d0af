// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoGLRenderer.h
 * @brief Internal to ITAOCore: the OpenGL 3.3 core id-image renderer shared by
 *        the OSMesa and EGL backends, and the interface of the small object
 *        that gives it a GL context.
 *
 * The renderer (itaoGLRenderer.cxx) owns a thread; every GL call, and every
 * call of the context provider below except its constructor, happens on it.
 * So the host application's own GL context (ParaView's) is never made
 * current, changed or released, and several backends render concurrently.
 * A provider only has to make a context current on that thread and hand out
 * entry points: the id program, vertex upload, framebuffer, tiling and read
 * back are the same code whatever the context comes from, which is why the
 * OSMesa and EGL backends give the same ids on the same Mesa rasteriser.
 */
#ifndef itaoGLRenderer_h
#define itaoGLRenderer_h

#include "itaoVisibility.h"

#include <initializer_list>
#include <memory>
#include <string>

namespace itao
{

/// A GL entry point as the context libraries return it.
using GLProc = void (*)();

/**
 * Makes an OpenGL >= 3.3 core profile context current on the renderer's
 * thread. Whatever must be known before that thread runs (libraries loaded
 * with dlopen, environment variables read) is done by the factory that
 * constructs the provider, on the caller's thread.
 */
class GLContextProvider
{
public:
  virtual ~GLContextProvider() = default;

  /// Backend name used in GetName() and as the prefix of every error ("OSMesa", "EGL").
  virtual const char* GetName() const = 0;

  /// The library the entry points come from (for "... does not provide glX").
  virtual const std::string& GetLibraryName() const = 0;

  /**
   * Creates the context and makes it current on the calling thread (the
   * renderer's). Returns false with a complete message in `error` (prefixed
   * "<Name> backend: ") on failure; Release() is called either way.
   */
  virtual bool MakeCurrent(std::string& error) = 0;

  /// A GL entry point of the current context, nullptr if there is none.
  virtual GLProc GetProcAddress(const char* name) const = 0;

  /**
   * What was created, in words (the display/device chosen and so on); the
   * renderer appends GL_RENDERER. Called after a successful MakeCurrent.
   */
  virtual std::string Describe() const { return this->GetLibraryName(); }

  /// Releases and destroys whatever MakeCurrent created (safe to call twice).
  virtual void Release() = 0;
};

/**
 * The visibility backend rendering with `context`: starts the renderer's
 * thread, makes the context current there and builds the id program. Reads
 * ITAO_GL_MAX_TILE (largest tile side, for testing the tiling) and
 * ITAO_GL_CULL_CLOSED (GetGLCulling) on the caller's thread. Returns nullptr
 * and fills `error` on failure.
 */
std::unique_ptr<VisibilityBackend> CreateGLBackend(
  std::unique_ptr<GLContextProvider> context, std::string& error);

/// The faces a GL backend's last Render culled.
enum class GLCulling
{
  None,      ///< two-sided
  BackFaces, ///< GL_BACK: clockwise in the window
  FrontFaces ///< GL_FRONT: counter-clockwise in the window
};

/**
 * What the last Render of a backend made by CreateGLBackend culled: BackFaces
 * in every view when SetScene's cullBackFaces was set; otherwise, when the
 * scene is a closed, consistently oriented surface (itaoTopology.h) and the
 * whole scene lies beyond the camera's near plane, the faces turned away from
 * the eye (an exact shortcut: the id image is the two-sided one); None
 * otherwise, for a backend not made by CreateGLBackend, and before the first
 * Render. ITAO_GL_CULL_CLOSED=0 in the environment of CreateGLBackend turns
 * the shortcut off.
 */
GLCulling GetGLCulling(const VisibilityBackend& backend);

/// A run-time loaded library (OSMesa, EGL), found by OpenLibrary.
struct LoadedLibrary
{
  void* Handle = nullptr;
  std::string Name;    ///< the name that loaded
  bool Forced = false; ///< the name came from the environment variable
  std::string Tried;   ///< on failure: the names tried, comma separated
  std::string Reasons; ///< on failure: dlerror() of each, semicolon separated
};

/**
 * dlopen()s the library that the environment variable `variable` names, or
 * else the first of `defaults` that loads. It is deliberately never
 * dlclose()d: Mesa, LLVM and the drivers register exit handlers and
 * thread-local state that do not survive being unloaded; loading it again
 * only bumps dlopen's reference count.
 */
LoadedLibrary OpenLibrary(const char* variable, std::initializer_list<const char*> defaults);

} // namespace itao

#endif
