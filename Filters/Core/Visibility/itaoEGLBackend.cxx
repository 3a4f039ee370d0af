// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoEGLBackend.cxx
 * @brief Visibility backend rasterising triangle ids with OpenGL 3.3 core in
 *        a windowless EGL context: the EGL context provider of the shared GL
 *        renderer (itaoGLRenderer.h), so a GPU on a headless server renders
 *        exactly what the OSMesa backend renders.
 *
 * Nothing here links against libEGL or libGL: libEGL is dlopen()ed, its core
 * entry points come from dlsym, the extension and GL entry points from
 * eglGetProcAddress. The display order (devices with NVIDIA first, then
 * Mesa's surfaceless platform, then the default display) is documented at
 * CreateEGLBackend in itaoVisibility.h.
 *
 * Displays are initialised but never terminated: eglTerminate acts on the
 * display, not on one caller, and the handle of a device's display is shared
 * by every backend object of the process (and by the host application, if it
 * uses EGL itself), so terminating it would pull it away from them. Like the
 * library itself (never dlclose()d), a display stays for the process.
 */
#include "itaoGLRenderer.h"

#define EGL_EGL_PROTOTYPES 0 // types, enums and PFN typedefs only (no prototypes)
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <dlfcn.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

namespace itao
{
namespace
{

constexpr const char* PackageHint =
  "install the Debian packages libegl1 and libegl-mesa0 (Mesa's EGL: llvmpipe without a GPU), "
  "or the GPU driver's EGL (NVIDIA: libegl-nvidia0)";

/// The EGL entry points used, core ones from dlsym, extensions from eglGetProcAddress.
struct EGLLibrary
{
  std::string LibraryName;
  PFNEGLGETPROCADDRESSPROC GetProcAddress = nullptr;
  PFNEGLGETERRORPROC GetError = nullptr;
  PFNEGLQUERYSTRINGPROC QueryString = nullptr;
  PFNEGLGETDISPLAYPROC GetDisplay = nullptr;
  PFNEGLINITIALIZEPROC Initialize = nullptr;
  PFNEGLBINDAPIPROC BindAPI = nullptr;
  PFNEGLCHOOSECONFIGPROC ChooseConfig = nullptr;
  PFNEGLGETCONFIGATTRIBPROC GetConfigAttrib = nullptr;
  PFNEGLCREATECONTEXTPROC CreateContext = nullptr;
  PFNEGLDESTROYCONTEXTPROC DestroyContext = nullptr;
  PFNEGLCREATEPBUFFERSURFACEPROC CreatePbufferSurface = nullptr;
  PFNEGLDESTROYSURFACEPROC DestroySurface = nullptr;
  PFNEGLMAKECURRENTPROC MakeCurrent = nullptr;
  PFNEGLRELEASETHREADPROC ReleaseThread = nullptr;
  // Client extensions (nullptr when absent).
  PFNEGLGETPLATFORMDISPLAYEXTPROC GetPlatformDisplayEXT = nullptr;
  PFNEGLQUERYDEVICESEXTPROC QueryDevicesEXT = nullptr;
  PFNEGLQUERYDEVICESTRINGEXTPROC QueryDeviceStringEXT = nullptr;
  std::string ClientExtensions;
};

/// Whether the space-separated `list` contains `name` as a whole word.
bool HasExtension(const char* list, const char* name)
{
  if (!list)
  {
    return false;
  }
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n)
  {
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0'))
    {
      return true;
    }
  }
  return false;
}

std::string ErrorName(EGLint code)
{
  switch (code)
  {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_CURRENT_SURFACE:
      return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_NATIVE_PIXMAP:
      return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW:
      return "EGL_BAD_NATIVE_WINDOW";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE:
      return "EGL_BAD_SURFACE";
    case EGL_CONTEXT_LOST:
      return "EGL_CONTEXT_LOST";
    default:
    {
      char buf[32];
      std::snprintf(buf, sizeof(buf), "EGL error 0x%04X", static_cast<unsigned>(code));
      return buf;
    }
  }
}

/// dlopen()s libEGL (OpenLibrary) and fetches its entry points.
bool LoadEGL(EGLLibrary& api, std::string& error)
{
  const LoadedLibrary lib = OpenLibrary("ITAO_EGL_LIBRARY", { "libEGL.so.1", "libEGL.so" });
  void* handle = lib.Handle;
  api.LibraryName = lib.Name;
  const std::string hint = lib.Forced
    ? std::string(" (from ITAO_EGL_LIBRARY); ") + PackageHint + " or fix ITAO_EGL_LIBRARY"
    : std::string("; ") + PackageHint;
  if (!handle)
  {
    error = "EGL backend: could not load " + lib.Tried + " (" + lib.Reasons + ")" + hint;
    return false;
  }

  bool complete = true;
  auto core = [&](auto& fn, const char* name) {
    fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(dlsym(handle, name));
    complete = complete && fn;
  };
  core(api.GetProcAddress, "eglGetProcAddress");
  core(api.GetError, "eglGetError");
  core(api.QueryString, "eglQueryString");
  core(api.GetDisplay, "eglGetDisplay");
  core(api.Initialize, "eglInitialize");
  core(api.BindAPI, "eglBindAPI");
  core(api.ChooseConfig, "eglChooseConfig");
  core(api.GetConfigAttrib, "eglGetConfigAttrib");
  core(api.CreateContext, "eglCreateContext");
  core(api.DestroyContext, "eglDestroyContext");
  core(api.CreatePbufferSurface, "eglCreatePbufferSurface");
  core(api.DestroySurface, "eglDestroySurface");
  core(api.MakeCurrent, "eglMakeCurrent");
  core(api.ReleaseThread, "eglReleaseThread");
  if (!complete)
  {
    error = "EGL backend: " + api.LibraryName +
      " lacks core EGL 1.4 entry points (eglGetProcAddress ... eglReleaseThread)" + hint;
    return false;
  }

  // Client extensions: EGL_NO_DISPLAY queries need EGL_EXT_client_extensions
  // (otherwise the query fails, which reads as none).
  const char* client = api.QueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  api.GetError(); // clear EGL_BAD_DISPLAY where client extensions are unsupported
  api.ClientExtensions = client ? client : "";
  const char* ext = api.ClientExtensions.c_str();
  if (HasExtension(ext, "EGL_EXT_platform_base"))
  {
    api.GetPlatformDisplayEXT = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      api.GetProcAddress("eglGetPlatformDisplayEXT"));
  }
  if (HasExtension(ext, "EGL_EXT_device_enumeration") || HasExtension(ext, "EGL_EXT_device_base"))
  {
    api.QueryDevicesEXT =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(api.GetProcAddress("eglQueryDevicesEXT"));
  }
  if (HasExtension(ext, "EGL_EXT_device_query") || HasExtension(ext, "EGL_EXT_device_base"))
  {
    api.QueryDeviceStringEXT = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
      api.GetProcAddress("eglQueryDeviceStringEXT"));
  }
  return true;
}

/// Which steps of the display order to try (ITAO_EGL_PLATFORM, ITAO_EGL_DEVICE).
struct EGLSelection
{
  bool Device = true;
  bool Surfaceless = true;
  bool Default = true;
  int DeviceIndex = -1; ///< only this enumerated device (-1: all, NVIDIA first)
};

bool ReadSelection(EGLSelection& sel, std::string& error)
{
  if (const char* platform = std::getenv("ITAO_EGL_PLATFORM"))
  {
    const std::string p = platform;
    if (!p.empty())
    {
      sel.Device = p == "device";
      sel.Surfaceless = p == "surfaceless";
      sel.Default = p == "default";
      if (!sel.Device && !sel.Surfaceless && !sel.Default)
      {
        error = "EGL backend: ITAO_EGL_PLATFORM is '" + p +
          "'; it must be device, surfaceless or default (or unset: all three in that order)";
        return false;
      }
    }
  }
  if (const char* device = std::getenv("ITAO_EGL_DEVICE"))
  {
    if (*device)
    {
      char* end = nullptr;
      const long index = std::strtol(device, &end, 10);
      if (*end != '\0' || index < 0 || index > 1024)
      {
        error = std::string("EGL backend: ITAO_EGL_DEVICE is '") + device +
          "'; it must be the index (0, 1, ...) of an EGL device";
        return false;
      }
      sel.DeviceIndex = static_cast<int>(index);
    }
  }
  return true;
}

/// One display to try, and what it is in words.
struct Candidate
{
  EGLDisplay Display = EGL_NO_DISPLAY;
  std::string What;
  std::string Why; ///< set when no display handle could even be had
};

/// The PCI vendor behind a DRM node ("/dev/dri/card0" -> 0x10de), 0 if unknown.
unsigned long DrmVendor(const char* file)
{
  if (!file)
  {
    return 0;
  }
  const char* base = std::strrchr(file, '/');
  std::ifstream in(std::string("/sys/class/drm/") + (base ? base + 1 : file) + "/device/vendor");
  std::string text;
  if (!(in >> text))
  {
    return 0;
  }
  return std::strtoul(text.c_str(), nullptr, 16);
}

std::string Lower(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

/// The devices that eglQueryDevicesEXT lists (and ITAO_EGL_DEVICE allows);
/// false with a note when there are none.
bool EnumerateDevices(const EGLLibrary& egl, const EGLSelection& sel,
  std::vector<EGLDeviceEXT>& devices, std::string& notes)
{
  if (!egl.QueryDevicesEXT || !egl.GetPlatformDisplayEXT ||
    !HasExtension(egl.ClientExtensions.c_str(), "EGL_EXT_platform_device"))
  {
    notes += "device platform: no EGL_EXT_device_enumeration + EGL_EXT_platform_device; ";
    return false;
  }
  EGLint count = 0;
  if (!egl.QueryDevicesEXT(0, nullptr, &count) || count <= 0)
  {
    notes += "device platform: eglQueryDevicesEXT found no device (" +
      ErrorName(egl.GetError()) + "); ";
    return false;
  }
  devices.resize(static_cast<std::size_t>(count));
  if (!egl.QueryDevicesEXT(count, devices.data(), &count))
  {
    notes += "device platform: eglQueryDevicesEXT failed (" + ErrorName(egl.GetError()) + "); ";
    return false;
  }
  devices.resize(static_cast<std::size_t>(std::max<EGLint>(count, 0)));
  if (sel.DeviceIndex >= static_cast<int>(devices.size()))
  {
    notes += "device platform: ITAO_EGL_DEVICE=" + std::to_string(sel.DeviceIndex) +
      " but only " + std::to_string(devices.size()) + " device(s); ";
    return false;
  }
  return true;
}

/// A device as a candidate display, and its rank: 0 NVIDIA, 1 other GPU, 2 software.
struct RankedCandidate
{
  int Rank;
  Candidate C;
};

/// Device `i` of `count`: what it is (extensions, DRM node, driver) and its display.
RankedCandidate DeviceCandidate(
  const EGLLibrary& egl, EGLDeviceEXT device, std::size_t i, std::size_t count)
{
  // A query that is not supported only sets an error; clear it each time.
  auto query = [&](EGLint name) -> std::string {
    const char* s = egl.QueryDeviceStringEXT ? egl.QueryDeviceStringEXT(device, name) : nullptr;
    egl.GetError();
    return s ? s : "";
  };
  const std::string ext = query(EGL_EXTENSIONS);
  const bool software = HasExtension(ext.c_str(), "EGL_MESA_device_software");
  const std::string drmFile =
    HasExtension(ext.c_str(), "EGL_EXT_device_drm") ? query(EGL_DRM_DEVICE_FILE_EXT) : "";
  const std::string driver =
    HasExtension(ext.c_str(), "EGL_EXT_device_persistent_id") ? query(EGL_DRIVER_NAME_EXT) : "";
  const unsigned long vendor = DrmVendor(drmFile.empty() ? nullptr : drmFile.c_str());
  const bool nvidia = HasExtension(ext.c_str(), "EGL_NV_device_cuda") ||
    Lower(driver).find("nvidia") != std::string::npos || vendor == 0x10de;

  RankedCandidate r;
  r.Rank = nvidia ? 0 : software ? 2 : 1;
  r.C.What = "EGL device " + std::to_string(i) + " of " + std::to_string(count) +
    (nvidia ? " [NVIDIA]" : software ? " [software]" : " [GPU]");
  if (!drmFile.empty())
  {
    r.C.What += " " + drmFile;
  }
  if (!driver.empty())
  {
    r.C.What += " driver " + driver;
  }
  r.C.Display = egl.GetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, device, nullptr);
  if (r.C.Display == EGL_NO_DISPLAY)
  {
    r.C.Why = "eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT) failed (" +
      ErrorName(egl.GetError()) + ")";
  }
  return r;
}

/// The enumerated EGL devices as displays, NVIDIA first, software last.
void DeviceCandidates(
  const EGLLibrary& egl, const EGLSelection& sel, std::vector<Candidate>& out, std::string& notes)
{
  std::vector<EGLDeviceEXT> devices;
  if (!EnumerateDevices(egl, sel, devices, notes))
  {
    return;
  }
  std::vector<RankedCandidate> ranked;
  for (std::size_t i = 0; i < devices.size(); ++i)
  {
    if (sel.DeviceIndex < 0 || static_cast<std::size_t>(sel.DeviceIndex) == i)
    {
      ranked.push_back(DeviceCandidate(egl, devices[i], i, devices.size()));
    }
  }
  std::stable_sort(ranked.begin(), ranked.end(),
    [](const RankedCandidate& a, const RankedCandidate& b) { return a.Rank < b.Rank; });
  for (RankedCandidate& r : ranked)
  {
    out.push_back(std::move(r.C));
  }
}

// ---------------------------------------------------------------------------

class EGLContextProvider final : public GLContextProvider
{
public:
  EGLContextProvider(const EGLLibrary& api, const EGLSelection& sel)
    : Lib(api)
    , Selection(sel)
  {
  }

  const char* GetName() const override { return "EGL"; }
  const std::string& GetLibraryName() const override { return this->Lib.LibraryName; }
  std::string Describe() const override { return this->Lib.LibraryName + ", " + this->Chosen; }

  bool MakeCurrent(std::string& error) override;

  GLProc GetProcAddress(const char* name) const override
  {
    return reinterpret_cast<GLProc>(this->Lib.GetProcAddress(name));
  }

  void Release() override;

private:
  /// Makes a GL 3.3 core context current on `display`; else says why in `why`.
  bool TryDisplay(EGLDisplay display, std::string& why, bool& initialised);
  /// eglInitialize, the version in words, a core profile possible, eglBindAPI.
  bool InitializeDisplay(EGLDisplay display, std::string& version, const char*& ext,
    std::string& why, bool& initialised);
  /// A pbuffer-capable config, else none (EGL_KHR_no_config_context), else any.
  bool ChooseConfig(EGLDisplay display, const char* ext, bool surfaceless, EGLConfig& config,
    bool& pbufferConfig, std::string& why);
  /// Makes `context` current with no surface, else on a 1x1 pbuffer (then kept
  /// in Surface); on failure destroys `context` and says why.
  bool MakeContextCurrent(EGLDisplay display, EGLConfig config, EGLContext context,
    bool surfaceless, bool pbufferConfig, std::string& how, std::string& why);

  EGLLibrary Lib;
  EGLSelection Selection;
  EGLDisplay Display = EGL_NO_DISPLAY;
  EGLContext Context = EGL_NO_CONTEXT;
  EGLSurface Surface = EGL_NO_SURFACE;
  std::string Chosen; ///< the display that won, in words
};

bool EGLContextProvider::MakeCurrent(std::string& error)
{
  std::vector<Candidate> candidates;
  std::string notes;
  if (this->Selection.Device)
  {
    DeviceCandidates(this->Lib, this->Selection, candidates, notes);
  }
  if (this->Selection.Surfaceless)
  {
    if (this->Lib.GetPlatformDisplayEXT &&
      HasExtension(this->Lib.ClientExtensions.c_str(), "EGL_MESA_platform_surfaceless"))
    {
      Candidate c;
      c.What = "EGL_MESA_platform_surfaceless";
      c.Display = this->Lib.GetPlatformDisplayEXT(
        EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
      if (c.Display == EGL_NO_DISPLAY)
      {
        c.Why = "eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA) failed (" +
          ErrorName(this->Lib.GetError()) + ")";
      }
      candidates.push_back(std::move(c));
    }
    else
    {
      notes += "surfaceless platform: no EGL_MESA_platform_surfaceless; ";
    }
  }
  if (this->Selection.Default)
  {
    Candidate c;
    c.What = "eglGetDisplay(EGL_DEFAULT_DISPLAY)";
    c.Display = this->Lib.GetDisplay(EGL_DEFAULT_DISPLAY);
    if (c.Display == EGL_NO_DISPLAY)
    {
      c.Why = "no default display (" + ErrorName(this->Lib.GetError()) + ")";
    }
    candidates.push_back(std::move(c));
  }

  bool anyInitialised = false;
  std::string attempts;
  for (const Candidate& c : candidates)
  {
    std::string why = c.Why;
    bool initialised = false;
    if (why.empty() && this->TryDisplay(c.Display, why, initialised))
    {
      this->Chosen = c.What + ", " + this->Chosen;
      return true;
    }
    anyInitialised = anyInitialised || initialised;
    attempts += c.What + ": " + why + "; ";
  }
  attempts += notes;
  if (attempts.size() >= 2)
  {
    attempts.resize(attempts.size() - 2); // the last "; "
  }
  error = "EGL backend: " + this->Lib.LibraryName +
    (anyInitialised ? " gave no OpenGL 3.3 core profile context on any display ("
                    : " found no EGL display it could initialise (") +
    attempts + "); " + PackageHint;
  return false;
}

bool EGLContextProvider::TryDisplay(EGLDisplay display, std::string& why, bool& initialised)
{
  std::string version;
  const char* ext = nullptr;
  if (!this->InitializeDisplay(display, version, ext, why, initialised))
  {
    return false;
  }
  // A config that can back a 1x1 pbuffer if surfaceless contexts are not
  // supported; else none at all (EGL_KHR_no_config_context), else any.
  const bool surfaceless = HasExtension(ext, "EGL_KHR_surfaceless_context");
  EGLConfig config = nullptr;
  bool pbufferConfig = false;
  if (!this->ChooseConfig(display, ext, surfaceless, config, pbufferConfig, why))
  {
    why = version + why;
    return false;
  }
  const EGLLibrary& egl = this->Lib;
  const EGLint contextAttribs[] = { EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
    EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE };
  EGLContext context = egl.CreateContext(display, config, EGL_NO_CONTEXT, contextAttribs);
  if (context == EGL_NO_CONTEXT)
  {
    why = version + ": eglCreateContext for OpenGL 3.3 core profile failed (" +
      ErrorName(egl.GetError()) + ")";
    return false;
  }
  std::string how;
  if (!this->MakeContextCurrent(display, config, context, surfaceless, pbufferConfig, how, why))
  {
    why = version + why;
    return false;
  }
  this->Display = display;
  this->Context = context;
  this->Chosen = version + ", current with " + how;
  return true;
}

bool EGLContextProvider::InitializeDisplay(EGLDisplay display, std::string& version,
  const char*& ext, std::string& why, bool& initialised)
{
  const EGLLibrary& egl = this->Lib;
  EGLint major = 0, minor = 0;
  if (!egl.Initialize(display, &major, &minor))
  {
    why = "eglInitialize failed (" + ErrorName(egl.GetError()) + ")";
    return false;
  }
  initialised = true;
  ext = egl.QueryString(display, EGL_EXTENSIONS);
  const char* vendor = egl.QueryString(display, EGL_VENDOR);
  version = "EGL " + std::to_string(major) + "." + std::to_string(minor) + " (" +
    (vendor ? vendor : "unknown vendor") + ")";
  // The context attributes of TryDisplay are EGL 1.5's, with the same values as EGL_KHR_create_context's.
  if ((major == 1 && minor < 5) && !HasExtension(ext, "EGL_KHR_create_context"))
  {
    why = version + " has neither EGL 1.5 nor EGL_KHR_create_context (no core profile)";
    return false;
  }
  if (!egl.BindAPI(EGL_OPENGL_API))
  {
    why = version + ": eglBindAPI(EGL_OPENGL_API) failed, no desktop OpenGL (" +
      ErrorName(egl.GetError()) + ")";
    return false;
  }
  return true;
}

bool EGLContextProvider::ChooseConfig(EGLDisplay display, const char* ext, bool surfaceless,
  EGLConfig& config, bool& pbufferConfig, std::string& why)
{
  const EGLLibrary& egl = this->Lib;
  const EGLint pbufferAttribs[] = { EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
    EGL_OPENGL_BIT, EGL_NONE };
  const EGLint anyAttribs[] = { EGL_SURFACE_TYPE, EGL_DONT_CARE, EGL_RENDERABLE_TYPE,
    EGL_OPENGL_BIT, EGL_NONE };
  EGLint numConfigs = 0;
  pbufferConfig = egl.ChooseConfig(display, pbufferAttribs, &config, 1, &numConfigs) &&
    numConfigs > 0;
  if (pbufferConfig)
  {
    return true;
  }
  config = nullptr;
  if (surfaceless && HasExtension(ext, "EGL_KHR_no_config_context"))
  {
    config = EGL_NO_CONFIG_KHR;
  }
  else if (!(egl.ChooseConfig(display, anyAttribs, &config, 1, &numConfigs) && numConfigs > 0))
  {
    why = ": no EGL config renders OpenGL (" + ErrorName(egl.GetError()) + ")";
    return false;
  }
  return true;
}

bool EGLContextProvider::MakeContextCurrent(EGLDisplay display, EGLConfig config,
  EGLContext context, bool surfaceless, bool pbufferConfig, std::string& how, std::string& why)
{
  const EGLLibrary& egl = this->Lib;
  how = "no surface";
  if (surfaceless && egl.MakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) == EGL_TRUE)
  {
    return true;
  }
  const std::string surfacelessWhy = surfaceless
    ? "surfaceless eglMakeCurrent failed (" + ErrorName(egl.GetError()) + ")"
    : "no EGL_KHR_surfaceless_context";
  const EGLint size[] = { EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE };
  EGLSurface surface =
    pbufferConfig ? egl.CreatePbufferSurface(display, config, size) : EGL_NO_SURFACE;
  if (surface != EGL_NO_SURFACE && egl.MakeCurrent(display, surface, surface, context) == EGL_TRUE)
  {
    this->Surface = surface;
    how = "1x1 pbuffer";
    return true;
  }
  why = ": " + surfacelessWhy + ", and " +
    (pbufferConfig ? "no current 1x1 pbuffer (" + ErrorName(egl.GetError()) + ")"
                   : std::string("no pbuffer config"));
  if (surface != EGL_NO_SURFACE)
  {
    egl.DestroySurface(display, surface);
  }
  egl.DestroyContext(display, context);
  return false;
}

void EGLContextProvider::Release()
{
  if (this->Context == EGL_NO_CONTEXT)
  {
    this->Lib.ReleaseThread(); // what a failed MakeCurrent left (bound API, errors)
    return;
  }
  this->Lib.MakeCurrent(this->Display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (this->Surface != EGL_NO_SURFACE)
  {
    this->Lib.DestroySurface(this->Display, this->Surface);
  }
  this->Lib.DestroyContext(this->Display, this->Context);
  this->Lib.ReleaseThread(); // this thread's EGL state (bound API, errors)
  this->Context = EGL_NO_CONTEXT;
  this->Surface = EGL_NO_SURFACE;
}

} // namespace

std::unique_ptr<VisibilityBackend> CreateEGLBackend(std::string& error)
{
  EGLLibrary api;
  EGLSelection selection;
  if (!LoadEGL(api, error) || !ReadSelection(selection, error))
  {
    return nullptr;
  }
  return CreateGLBackend(std::make_unique<EGLContextProvider>(api, selection), error);
}

} // namespace itao
