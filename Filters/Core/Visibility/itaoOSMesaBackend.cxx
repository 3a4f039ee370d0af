// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoOSMesaBackend.cxx
 * @brief Visibility backend rasterising triangle ids with OSMesa (software
 *        OpenGL 3.3 core profile): the OSMesa context provider of the shared
 *        GL renderer (itaoGLRenderer.h).
 *
 * Nothing here links against libGL or libOSMesa: libOSMesa is dlopen()ed and
 * every GL entry point comes from OSMesaGetProcAddress. The context lives on
 * the renderer's thread, so the host application's own GL context
 * (ParaView's) is never made current, changed or released, and several
 * backend objects can render concurrently.
 */
#include "itaoGLRenderer.h"

#include <GL/glcorearb.h> // types, enums and PFN typedefs only (no prototypes)

#include <dlfcn.h>

#include <cstdlib>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

namespace itao
{
namespace
{

// ---------------------------------------------------------------------------
// OSMesa entry points (from GL/osmesa.h, which cannot be included together
// with glcorearb.h because it pulls in GL/gl.h).

struct osmesa_context;
using OSMesaContext = osmesa_context*;
using OSMesaProc = void (*)();
using PFNOSMESACREATECONTEXTATTRIBS = OSMesaContext (*)(const int* attribList, OSMesaContext share);
using PFNOSMESAMAKECURRENT = GLboolean (*)(
  OSMesaContext ctx, void* buffer, GLenum type, GLsizei width, GLsizei height);
using PFNOSMESADESTROYCONTEXT = void (*)(OSMesaContext ctx);
using PFNOSMESAGETPROCADDRESS = OSMesaProc (*)(const char* name);

constexpr int OSMESA_FORMAT = 0x22;
constexpr int OSMESA_RGBA = GL_RGBA;
constexpr int OSMESA_DEPTH_BITS = 0x30;
constexpr int OSMESA_STENCIL_BITS = 0x31;
constexpr int OSMESA_ACCUM_BITS = 0x32;
constexpr int OSMESA_PROFILE = 0x33;
constexpr int OSMESA_CORE_PROFILE = 0x34;
constexpr int OSMESA_CONTEXT_MAJOR_VERSION = 0x36;
constexpr int OSMESA_CONTEXT_MINOR_VERSION = 0x37;

struct OSMesaAPI
{
  std::string LibraryName;
  PFNOSMESACREATECONTEXTATTRIBS CreateContextAttribs = nullptr;
  PFNOSMESAMAKECURRENT MakeCurrent = nullptr;
  PFNOSMESADESTROYCONTEXT DestroyContext = nullptr;
  PFNOSMESAGETPROCADDRESS GetProcAddress = nullptr;
};

/// dlopen()s libOSMesa (OpenLibrary) and fetches the four OSMesa entry points.
bool LoadOSMesa(OSMesaAPI& api, std::string& error)
{
  const LoadedLibrary lib =
    OpenLibrary("ITAO_OSMESA_LIBRARY", { "libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so" });
  void* handle = lib.Handle;
  api.LibraryName = lib.Name;
  const std::string hint = lib.Forced
    ? " (from ITAO_OSMESA_LIBRARY); install the Debian package libosmesa6 or fix ITAO_OSMESA_LIBRARY"
    : "; install the Debian package libosmesa6";
  if (!handle)
  {
    error = "OSMesa backend: could not load " + lib.Tried + " (" + lib.Reasons + ")" + hint;
    return false;
  }

  api.CreateContextAttribs =
    reinterpret_cast<PFNOSMESACREATECONTEXTATTRIBS>(dlsym(handle, "OSMesaCreateContextAttribs"));
  api.MakeCurrent = reinterpret_cast<PFNOSMESAMAKECURRENT>(dlsym(handle, "OSMesaMakeCurrent"));
  api.DestroyContext =
    reinterpret_cast<PFNOSMESADESTROYCONTEXT>(dlsym(handle, "OSMesaDestroyContext"));
  api.GetProcAddress =
    reinterpret_cast<PFNOSMESAGETPROCADDRESS>(dlsym(handle, "OSMesaGetProcAddress"));
  if (!api.CreateContextAttribs || !api.MakeCurrent || !api.DestroyContext ||
    !api.GetProcAddress)
  {
    error = "OSMesa backend: " + api.LibraryName +
      " lacks OSMesaCreateContextAttribs/OSMesaMakeCurrent/OSMesaDestroyContext/"
      "OSMesaGetProcAddress (Mesa >= 12 is needed)" +
      hint;
    return false;
  }
  return true;
}

// ---------------------------------------------------------------------------

/// An OSMesa context current on a 1x1 RGBA buffer (the renderer draws into
/// its own framebuffer object).
class OSMesaContextProvider final : public GLContextProvider
{
public:
  explicit OSMesaContextProvider(const OSMesaAPI& api)
    : OSMesa(api)
  {
  }
  const char* GetName() const override { return "OSMesa"; }
  const std::string& GetLibraryName() const override { return this->OSMesa.LibraryName; }

  bool MakeCurrent(std::string& error) override
  {
    const int attribs[] = { OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0,
      OSMESA_STENCIL_BITS, 0, OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
      OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0 };
    this->Context = this->OSMesa.CreateContextAttribs(attribs, nullptr);
    if (!this->Context)
    {
      error = "OSMesa backend: " + this->OSMesa.LibraryName +
        " could not create an OpenGL 3.3 core profile context; install the Debian package "
        "libosmesa6 (Mesa >= 12 with the llvmpipe driver)";
      return false;
    }
    if (!this->OSMesa.MakeCurrent(this->Context, this->Buffer, GL_UNSIGNED_BYTE, 1, 1))
    {
      error = "OSMesa backend: OSMesaMakeCurrent failed";
      return false;
    }
    return true;
  }

  GLProc GetProcAddress(const char* name) const override
  {
    return reinterpret_cast<GLProc>(this->OSMesa.GetProcAddress(name));
  }

  void Release() override
  {
    if (!this->Context)
    {
      return;
    }
    this->OSMesa.MakeCurrent(nullptr, nullptr, 0, 0, 0);
    this->OSMesa.DestroyContext(this->Context);
    this->Context = nullptr;
  }

private:
  OSMesaAPI OSMesa;
  OSMesaContext Context = nullptr;
  unsigned char Buffer[4] = {}; ///< the 1x1 RGBA buffer OSMesaMakeCurrent needs
};

} // namespace

std::unique_ptr<VisibilityBackend> CreateOSMesaBackend(std::string& error)
{
  OSMesaAPI api;
  if (!LoadOSMesa(api, error))
  {
    return nullptr;
  }
  return CreateGLBackend(std::make_unique<OSMesaContextProvider>(api), error);
}

} // namespace itao
