// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoGLRenderer.cxx
 * @brief The id-image renderer of the OSMesa and EGL backends (OpenGL 3.3
 *        core profile; the context comes from a GLContextProvider).
 *
 * Nothing here links against libGL: every GL entry point comes from the
 * provider (OSMesaGetProcAddress, eglGetProcAddress). The context lives on a
 * thread owned by the backend object (itaoGLRenderer.h).
 *
 * Each triangle is unrolled into three vertices carrying `triangle index + 1`
 * as a flat integer attribute; the fragment shader writes it into an R32UI
 * renderbuffer, which is read back straight into the caller's id image.
 */
#include "itaoGLRenderer.h"

#include "itaoTopology.h"

#include <GL/glcorearb.h> // types, enums and PFN typedefs only (no prototypes)

#include <dlfcn.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstddef>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <thread>
#include <vector>

namespace itao
{
namespace
{

// ---------------------------------------------------------------------------
// The GL entry points the renderer uses, fetched from the context provider.

#define ITAO_GL_FUNCTIONS(X)                                                                      \
  X(PFNGLGETERRORPROC, GetError)                                                                  \
  X(PFNGLGETINTEGERVPROC, GetIntegerv)                                                            \
  X(PFNGLGETSTRINGPROC, GetString)                                                                \
  X(PFNGLENABLEPROC, Enable)                                                                      \
  X(PFNGLDISABLEPROC, Disable)                                                                    \
  X(PFNGLFRONTFACEPROC, FrontFace)                                                                \
  X(PFNGLCULLFACEPROC, CullFace)                                                                  \
  X(PFNGLDEPTHFUNCPROC, DepthFunc)                                                                \
  X(PFNGLVIEWPORTPROC, Viewport)                                                                  \
  X(PFNGLPIXELSTOREIPROC, PixelStorei)                                                            \
  X(PFNGLCLEARBUFFERUIVPROC, ClearBufferuiv)                                                      \
  X(PFNGLCLEARBUFFERFVPROC, ClearBufferfv)                                                        \
  X(PFNGLDRAWARRAYSPROC, DrawArrays)                                                              \
  X(PFNGLREADPIXELSPROC, ReadPixels)                                                              \
  X(PFNGLGENBUFFERSPROC, GenBuffers)                                                              \
  X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                                                        \
  X(PFNGLBINDBUFFERPROC, BindBuffer)                                                              \
  X(PFNGLBUFFERDATAPROC, BufferData)                                                              \
  X(PFNGLMAPBUFFERRANGEPROC, MapBufferRange)                                                      \
  X(PFNGLUNMAPBUFFERPROC, UnmapBuffer)                                                            \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                                                    \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)                                              \
  X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                                                    \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)                                    \
  X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)                                            \
  X(PFNGLVERTEXATTRIBIPOINTERPROC, VertexAttribIPointer)                                          \
  X(PFNGLCREATESHADERPROC, CreateShader)                                                          \
  X(PFNGLSHADERSOURCEPROC, ShaderSource)                                                          \
  X(PFNGLCOMPILESHADERPROC, CompileShader)                                                        \
  X(PFNGLGETSHADERIVPROC, GetShaderiv)                                                            \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                                                  \
  X(PFNGLDELETESHADERPROC, DeleteShader)                                                          \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram)                                                        \
  X(PFNGLATTACHSHADERPROC, AttachShader)                                                          \
  X(PFNGLLINKPROGRAMPROC, LinkProgram)                                                            \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                                                          \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                                                \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                                                        \
  X(PFNGLUSEPROGRAMPROC, UseProgram)                                                              \
  X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                                              \
  X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv)                                                  \
  X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers)                                                    \
  X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)                                              \
  X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                                                    \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus)                                      \
  X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer)                                    \
  X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers)                                                  \
  X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers)                                            \
  X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer)                                                  \
  X(PFNGLRENDERBUFFERSTORAGEPROC, RenderbufferStorage)

struct GLFunctions
{
#define ITAO_GL_MEMBER(type, name) type name = nullptr;
  ITAO_GL_FUNCTIONS(ITAO_GL_MEMBER)
#undef ITAO_GL_MEMBER

  /// Fetches every entry point; on failure names the first missing one.
  bool Load(const GLContextProvider& context, std::string& missing)
  {
#define ITAO_GL_LOAD(type, name)                                                                  \
  this->name = reinterpret_cast<type>(context.GetProcAddress("gl" #name));                        \
  if (!this->name)                                                                                \
  {                                                                                               \
    missing = "gl" #name;                                                                         \
    return false;                                                                                 \
  }
    ITAO_GL_FUNCTIONS(ITAO_GL_LOAD)
#undef ITAO_GL_LOAD
    return true;
  }
};

// ---------------------------------------------------------------------------

/**
 * A thread that runs one job at a time for its callers: Call() hands a
 * callable to the thread and blocks until it has run. Jobs are passed by
 * address (no std::function), so a call allocates nothing.
 */
class WorkerThread
{
public:
  WorkerThread()
    : Thread([this] { this->Loop(); })
  {
  }

  ~WorkerThread()
  {
    {
      std::lock_guard<std::mutex> lock(this->Mutex);
      this->Quit = true;
    }
    this->Wake.notify_all();
    this->Thread.join();
  }

  WorkerThread(const WorkerThread&) = delete;
  WorkerThread& operator=(const WorkerThread&) = delete;

  template <typename F>
  void Call(F& job)
  {
    std::lock_guard<std::mutex> serialise(this->CallMutex);
    std::unique_lock<std::mutex> lock(this->Mutex);
    this->Job = &job;
    this->Invoke = [](void* f) { (*static_cast<F*>(f))(); };
    this->Pending = true;
    this->Wake.notify_all();
    this->Wake.wait(lock, [this] { return !this->Pending; });
  }

private:
  void Loop()
  {
    std::unique_lock<std::mutex> lock(this->Mutex);
    for (;;)
    {
      this->Wake.wait(lock, [this] { return this->Pending || this->Quit; });
      if (!this->Pending)
      {
        return; // Quit, and nothing left to run
      }
      lock.unlock();
      this->Invoke(this->Job);
      lock.lock();
      this->Pending = false;
      this->Wake.notify_all();
    }
  }

  std::mutex CallMutex; ///< one caller at a time
  std::mutex Mutex;     ///< guards Job, Invoke, Pending, Quit
  std::condition_variable Wake;
  void* Job = nullptr;
  void (*Invoke)(void*) = nullptr;
  bool Pending = false;
  bool Quit = false;
  std::thread Thread; ///< last: starts once the members above exist
};

// ---------------------------------------------------------------------------

const char* const VertexShaderSource = R"(#version 330 core
layout(location = 0) in vec3 aPosition;
layout(location = 1) in uint aId;
uniform mat4 uMatrix;
flat out uint vId;
void main()
{
  vId = aId;
  gl_Position = uMatrix * vec4(aPosition, 1.0);
}
)";

const char* const FragmentShaderSource = R"(#version 330 core
flat in uint vId;
layout(location = 0) out uint fId;
void main()
{
  fId = vId;
}
)";

/// One unrolled vertex: position and the id of its triangle.
struct Vertex
{
  float X, Y, Z;
  uint32_t Id;
};
static_assert(sizeof(Vertex) == 16, "Vertex must be tightly packed");

/**
 * clip = M * (x, y, z, 1) for camera `cam`, row-major, in double. The view
 * part has rows Right, Up, -Forward (eye space looks down -z); the projection
 * maps the ray through NDC (x, y) (itaoTypes.h) to (x, y) and the distances
 * Near/Far along Forward to depth -1/+1.
 */
void CameraMatrix(const Camera& cam, double m[4][4])
{
  double view[4][4] = {};
  for (int k = 0; k < 3; ++k)
  {
    view[0][k] = cam.Right[k];
    view[1][k] = cam.Up[k];
    view[2][k] = -cam.Forward[k];
  }
  for (int r = 0; r < 3; ++r)
  {
    view[r][3] = -(view[r][0] * cam.Eye[0] + view[r][1] * cam.Eye[1] + view[r][2] * cam.Eye[2]);
  }
  view[3][3] = 1.0;

  const double n = cam.Near, f = cam.Far, h = cam.HalfExtent;
  double proj[4][4] = {};
  proj[0][0] = 1.0 / h;
  proj[1][1] = 1.0 / h;
  if (cam.Proj == Projection::Perspective)
  {
    // x_ndc = (x_eye / -z_eye) / h; w_clip = -z_eye.
    proj[2][2] = -(f + n) / (f - n);
    proj[2][3] = -2.0 * f * n / (f - n);
    proj[3][2] = -1.0;
  }
  else
  {
    proj[2][2] = -2.0 / (f - n);
    proj[2][3] = -(f + n) / (f - n);
    proj[3][3] = 1.0;
  }

  for (int r = 0; r < 4; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      m[r][c] = proj[r][0] * view[0][c] + proj[r][1] * view[1][c] + proj[r][2] * view[2][c] +
        proj[r][3] * view[3][c];
    }
  }
}

std::string Hex(unsigned value)
{
  char buf[16];
  std::snprintf(buf, sizeof(buf), "0x%04X", value);
  return buf;
}

// ---------------------------------------------------------------------------

class GLBackend final : public VisibilityBackend
{
public:
  explicit GLBackend(std::unique_ptr<GLContextProvider> context)
    : Context(std::move(context))
  {
  }

  /// Makes the context current on the worker, builds the program and vertex array.
  bool Initialize(std::string& error);

  ~GLBackend() override;

  const char* GetName() const override { return this->Context->GetName(); }
  std::string GetDescription() const override { return this->Description; }
  bool SetScene(const Scene& scene, bool cullBackFaces, std::string& error) override;
  bool Render(const Camera& cam, uint32_t* image, std::string& error) override;

private:
  // Everything below runs on, or is only touched by, the worker thread
  // (Initialize sets MaxTile before the first job is posted).
  bool InitializeGL(std::string& error);
  bool LoadEntryPoints(std::string& error);
  bool ChooseMaxTile(std::string& error);
  bool BuildProgram(std::string& error);
  void CreateObjects();
  bool UploadScene(const Scene& scene, bool cullBackFaces, std::string& error);
  bool ValidateScene(const Scene& scene, std::string& error);
  void ChooseSceneCulling(const Scene& scene, bool cullBackFaces);
  bool FillVertexBuffer(const Scene& scene, std::string& error);
  bool RenderImage(const Camera& cam, uint32_t* image, std::string& error);
  void ApplyCulling(const Camera& cam);
  void DrawTiles(const Camera& cam, int targetSize, uint32_t* image);
  bool ResizeTarget(int size, std::string& error);
  bool CompileShader(GLenum type, const char* source, GLuint& shader, std::string& error);
  /// Drains the GL error flags; returns false naming the first one.
  bool CheckGLError(const char* where, std::string& error);
  void ReleaseGL();

  /// "<Name> backend: ", the prefix of every error message.
  std::string Prefix() const { return std::string(this->Context->GetName()) + " backend: "; }

  std::unique_ptr<GLContextProvider> Context;
  bool Current = false; ///< Context->MakeCurrent succeeded (and Release is due)
  bool Loaded = false;  ///< every entry point in `gl` was found
  std::string Description;
  GLFunctions gl;
  GLuint Program = 0;
  GLint MatrixLocation = -1;
  GLuint VertexArray = 0;
  GLuint VertexBuffer = 0;
  GLsizei VertexCount = 0;
  GLuint Framebuffer = 0;
  GLuint ColorBuffer = 0;
  GLuint DepthBuffer = 0;
  int TargetSize = 0; ///< side of the renderbuffers (0: not allocated yet)
  int MaxTile = 0;    ///< largest square the target and viewport can hold

  bool CullClosed = true; ///< cull on closed surfaces (ITAO_GL_CULL_CLOSED=0 turns it off)
  bool UserCull = false;  ///< SetScene's cullBackFaces: cull GL_BACK in every view
  int ClosedSide = 0;     ///< +1 Outward, -1 Inward closed surface, 0 neither (or not analysed)
  BoundingSphere Bound; ///< holds every point of the scene
  GLCulling Culling = GLCulling::None;                 ///< what the last Render culled

public:
  /// The faces the last Render culled (GetGLCulling).
  GLCulling GetCulling() const { return this->Culling; }

private:

  WorkerThread Worker; ///< last: joined before the members above go away
};

bool GLBackend::Initialize(std::string& error)
{
  // Read here, on the caller's thread, like the providers' own variables.
  if (const char* env = std::getenv("ITAO_GL_MAX_TILE"))
  {
    const long requested = std::strtol(env, nullptr, 10);
    this->MaxTile = requested > 0 && requested <= INT_MAX ? static_cast<int>(requested) : 0;
  }
  if (const char* env = std::getenv("ITAO_GL_CULL_CLOSED"))
  {
    this->CullClosed = std::strcmp(env, "0") != 0;
  }
  bool ok = false;
  auto job = [&] { ok = this->InitializeGL(error); };
  this->Worker.Call(job);
  return ok;
}

GLBackend::~GLBackend()
{
  auto job = [this] { this->ReleaseGL(); };
  this->Worker.Call(job);
}

bool GLBackend::SetScene(const Scene& scene, bool cullBackFaces, std::string& error)
{
  bool ok = false;
  auto job = [&] { ok = this->UploadScene(scene, cullBackFaces, error); };
  this->Worker.Call(job);
  return ok;
}

bool GLBackend::Render(const Camera& cam, uint32_t* image, std::string& error)
{
  bool ok = false;
  auto job = [&] { ok = this->RenderImage(cam, image, error); };
  this->Worker.Call(job);
  return ok;
}

bool GLBackend::InitializeGL(std::string& error)
{
  this->Current = this->Context->MakeCurrent(error);
  if (!this->Current)
  {
    this->Context->Release();
    return false;
  }
  if (!this->LoadEntryPoints(error) || !this->ChooseMaxTile(error) || !this->BuildProgram(error))
  {
    return false;
  }
  this->CreateObjects();

  // Fixed state: exact integer ids, nearest surface wins. Culling is chosen
  // per view (ApplyCulling); counter-clockwise in the window is the front.
  this->gl.Enable(GL_DEPTH_TEST);
  this->gl.DepthFunc(GL_LESS);
  this->gl.Disable(GL_BLEND);
  this->gl.Disable(GL_DITHER);
  this->gl.Disable(GL_MULTISAMPLE);
  this->gl.Disable(GL_CULL_FACE);
  this->gl.FrontFace(GL_CCW);
  this->gl.CullFace(GL_BACK);
  this->gl.PixelStorei(GL_PACK_ALIGNMENT, 4);
  return this->CheckGLError("initialisation", error);
}

bool GLBackend::LoadEntryPoints(std::string& error)
{
  std::string missing;
  if (!this->gl.Load(*this->Context, missing))
  {
    error = this->Prefix() + this->Context->GetLibraryName() + " does not provide " + missing;
    return false;
  }
  this->Loaded = true;
  const auto* renderer = reinterpret_cast<const char*>(this->gl.GetString(GL_RENDERER));
  const auto* version = reinterpret_cast<const char*>(this->gl.GetString(GL_VERSION));
  this->Description = std::string(this->Context->GetName()) + " (" + this->Context->Describe() +
    "; GL_RENDERER " + (renderer ? renderer : "?") + ", GL_VERSION " + (version ? version : "?") +
    ")";
  return true;
}

bool GLBackend::ChooseMaxTile(std::string& error)
{
  // What both the renderbuffers and the viewport can hold, or less when
  // ITAO_GL_MAX_TILE asked for it (MaxTile already holds that or 0).
  GLint maxRenderbuffer = 0, maxViewport[2] = { 0, 0 };
  this->gl.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &maxRenderbuffer);
  this->gl.GetIntegerv(GL_MAX_VIEWPORT_DIMS, maxViewport);
  const int glMax = std::min({ maxRenderbuffer, maxViewport[0], maxViewport[1] });
  this->MaxTile = this->MaxTile > 0 ? std::min(this->MaxTile, glMax) : glMax;
  if (this->MaxTile < 1)
  {
    error = this->Prefix() + "the GL context reports no usable renderbuffer/viewport size";
    return false;
  }
  return true;
}

bool GLBackend::BuildProgram(std::string& error)
{
  GLuint vs = 0, fs = 0;
  if (!this->CompileShader(GL_VERTEX_SHADER, VertexShaderSource, vs, error) ||
    !this->CompileShader(GL_FRAGMENT_SHADER, FragmentShaderSource, fs, error))
  {
    if (vs)
    {
      this->gl.DeleteShader(vs);
    }
    return false;
  }
  this->Program = this->gl.CreateProgram();
  this->gl.AttachShader(this->Program, vs);
  this->gl.AttachShader(this->Program, fs);
  this->gl.LinkProgram(this->Program);
  this->gl.DeleteShader(vs); // flagged; freed with the program
  this->gl.DeleteShader(fs);
  GLint linked = GL_FALSE;
  this->gl.GetProgramiv(this->Program, GL_LINK_STATUS, &linked);
  if (!linked)
  {
    char log[2048] = "";
    this->gl.GetProgramInfoLog(this->Program, sizeof(log), nullptr, log);
    error = this->Prefix() + std::string("linking the id program failed: ") + log;
    return false;
  }
  this->MatrixLocation = this->gl.GetUniformLocation(this->Program, "uMatrix");
  this->gl.UseProgram(this->Program);
  return true;
}

void GLBackend::CreateObjects()
{
  // Vertex layout: position (location 0) and integer id (location 1).
  this->gl.GenVertexArrays(1, &this->VertexArray);
  this->gl.BindVertexArray(this->VertexArray);
  this->gl.GenBuffers(1, &this->VertexBuffer);
  this->gl.BindBuffer(GL_ARRAY_BUFFER, this->VertexBuffer);
  this->gl.EnableVertexAttribArray(0);
  this->gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), nullptr);
  this->gl.EnableVertexAttribArray(1);
  this->gl.VertexAttribIPointer(1, 1, GL_UNSIGNED_INT, sizeof(Vertex),
    reinterpret_cast<const void*>(offsetof(Vertex, Id)));

  this->gl.GenFramebuffers(1, &this->Framebuffer);
  this->gl.GenRenderbuffers(1, &this->ColorBuffer);
  this->gl.GenRenderbuffers(1, &this->DepthBuffer);
  this->gl.BindFramebuffer(GL_FRAMEBUFFER, this->Framebuffer);
}

bool GLBackend::CompileShader(
  GLenum type, const char* source, GLuint& shader, std::string& error)
{
  shader = this->gl.CreateShader(type);
  this->gl.ShaderSource(shader, 1, &source, nullptr);
  this->gl.CompileShader(shader);
  GLint compiled = GL_FALSE;
  this->gl.GetShaderiv(shader, GL_COMPILE_STATUS, &compiled);
  if (compiled)
  {
    return true;
  }
  char log[2048] = "";
  this->gl.GetShaderInfoLog(shader, sizeof(log), nullptr, log);
  error = this->Prefix() + std::string("compiling the ") +
    (type == GL_VERTEX_SHADER ? "vertex" : "fragment") + " shader failed: " + log;
  this->gl.DeleteShader(shader);
  shader = 0;
  return false;
}

bool GLBackend::CheckGLError(const char* where, std::string& error)
{
  const GLenum first = this->gl.GetError();
  if (first == GL_NO_ERROR)
  {
    return true;
  }
  while (this->gl.GetError() != GL_NO_ERROR)
  {
  }
  error = this->Prefix() + std::string("GL error ") + Hex(first) + " during " + where;
  return false;
}

bool GLBackend::UploadScene(const Scene& scene, bool cullBackFaces, std::string& error)
{
  this->VertexCount = 0;
  if (!this->ValidateScene(scene, error))
  {
    return false;
  }
  this->ChooseSceneCulling(scene, cullBackFaces);
  if (!this->FillVertexBuffer(scene, error) || !this->CheckGLError("SetScene", error))
  {
    return false;
  }
  this->VertexCount = static_cast<GLsizei>(scene.GetNumberOfTriangles() * 3);
  return true;
}

bool GLBackend::ValidateScene(const Scene& scene, std::string& error)
{
  const std::size_t numTriangles = scene.GetNumberOfTriangles();
  const std::size_t numPoints = scene.GetNumberOfPoints();
  if (numTriangles > static_cast<std::size_t>(INT_MAX / 3))
  {
    error = this->Prefix() + "too many triangles (" + std::to_string(numTriangles) + ")";
    return false;
  }
  for (const uint32_t index : scene.Triangles)
  {
    if (index >= numPoints)
    {
      error = this->Prefix() + "triangle point index " + std::to_string(index) +
        " out of range (" + std::to_string(numPoints) + " points)";
      return false;
    }
  }
  return true;
}

/**
 * With `cullBackFaces` every view culls the faces that are clockwise in the
 * window. Otherwise, on a closed, consistently oriented surface
 * (ClosedOrientation: Outward or Inward) the views whose rays all start outside
 * it cull the faces turned away from the eye (ApplyCulling): there the first
 * hit of every ray faces the eye, so the id image is the two-sided one.
 * Open, inconsistent, flat and mixed surfaces are rendered two-sided.
 */
void GLBackend::ChooseSceneCulling(const Scene& scene, bool cullBackFaces)
{
  this->UserCull = cullBackFaces;
  this->ClosedSide = 0;
  if (!cullBackFaces && this->CullClosed && scene.GetNumberOfTriangles() > 0)
  {
    const SurfaceOrientation o = ClosedOrientation(scene);
    this->ClosedSide =
      o == SurfaceOrientation::Outward ? 1 : (o == SurfaceOrientation::Inward ? -1 : 0);
  }
  this->Bound = BoundScene(scene);
}

bool GLBackend::FillVertexBuffer(const Scene& scene, std::string& error)
{
  // Unroll straight into the buffer's storage (no host-side copy).
  const std::size_t numTriangles = scene.GetNumberOfTriangles();
  const GLsizeiptr bytes = static_cast<GLsizeiptr>(numTriangles * 3 * sizeof(Vertex));
  this->gl.BufferData(GL_ARRAY_BUFFER, bytes, nullptr, GL_STATIC_DRAW);
  if (bytes == 0)
  {
    return true;
  }
  auto* vertices = static_cast<Vertex*>(this->gl.MapBufferRange(
    GL_ARRAY_BUFFER, 0, bytes, GL_MAP_WRITE_BIT | GL_MAP_INVALIDATE_BUFFER_BIT));
  if (!vertices)
  {
    this->CheckGLError("SetScene", error);
    error = this->Prefix() + "could not map a vertex buffer of " + std::to_string(bytes) +
      " bytes (" + error + ")";
    return false;
  }
  const float* points = scene.Points.data();
  const uint32_t* triangles = scene.Triangles.data();
  for (std::size_t t = 0; t < numTriangles; ++t)
  {
    const uint32_t id = static_cast<uint32_t>(t + 1);
    for (int k = 0; k < 3; ++k)
    {
      const float* p = points + 3 * static_cast<std::size_t>(triangles[3 * t + k]);
      vertices[3 * t + k] = Vertex{ p[0], p[1], p[2], id };
    }
  }
  if (!this->gl.UnmapBuffer(GL_ARRAY_BUFFER))
  {
    error = this->Prefix() + "the vertex buffer was corrupted while mapped";
    return false;
  }
  return true;
}

bool GLBackend::ResizeTarget(int size, std::string& error)
{
  this->gl.BindRenderbuffer(GL_RENDERBUFFER, this->ColorBuffer);
  this->gl.RenderbufferStorage(GL_RENDERBUFFER, GL_R32UI, size, size);
  this->gl.BindRenderbuffer(GL_RENDERBUFFER, this->DepthBuffer);
  this->gl.RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, size, size);
  this->gl.FramebufferRenderbuffer(
    GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, this->ColorBuffer);
  this->gl.FramebufferRenderbuffer(
    GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, this->DepthBuffer);
  const GLenum status = this->gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
  if (!this->CheckGLError("render target allocation", error))
  {
    this->TargetSize = 0;
    return false;
  }
  if (status != GL_FRAMEBUFFER_COMPLETE)
  {
    error = this->Prefix() + "the " + std::to_string(size) + "x" + std::to_string(size) +
      " R32UI/DEPTH32F framebuffer is incomplete (status " + Hex(status) + ")";
    this->TargetSize = 0;
    return false;
  }
  this->TargetSize = size;
  return true;
}

/**
 * Culling for `cam`: GL_BACK in every view when SetScene asked for it; on a
 * closed surface, when the sphere of BoundScene lies beyond the near plane
 * (LiesBeyondNear: every ray starts outside the surface), the faces turned
 * away from the eye: clockwise in the window for an Outward surface seen by
 * a right-handed camera (Right x Up = -Forward), counter-clockwise when
 * either is mirrored; no culling otherwise.
 */
void GLBackend::ApplyCulling(const Camera& cam)
{
  GLCulling culling = this->UserCull ? GLCulling::BackFaces : GLCulling::None;
  if (!this->UserCull && this->ClosedSide != 0)
  {
    const bool beyondNear = LiesBeyondNear(this->Bound, cam);
    const double* r = cam.Right;
    const double* u = cam.Up;
    const double handed = -((r[1] * u[2] - r[2] * u[1]) * cam.Forward[0] +
      (r[2] * u[0] - r[0] * u[2]) * cam.Forward[1] + (r[0] * u[1] - r[1] * u[0]) * cam.Forward[2]);
    const double side = this->ClosedSide * handed;
    if (beyondNear && side != 0.0)
    {
      culling = side > 0.0 ? GLCulling::BackFaces : GLCulling::FrontFaces;
    }
  }
  if (culling == GLCulling::None)
  {
    this->gl.Disable(GL_CULL_FACE);
  }
  else
  {
    this->gl.Enable(GL_CULL_FACE);
    this->gl.CullFace(culling == GLCulling::BackFaces ? GL_BACK : GL_FRONT);
  }
  this->Culling = culling;
}

bool GLBackend::RenderImage(const Camera& cam, uint32_t* image, std::string& error)
{
  const int R = cam.Resolution;
  if (R < 1)
  {
    error = this->Prefix() + "invalid resolution " + std::to_string(R);
    return false;
  }
  const int targetSize = std::min(R, this->MaxTile);
  if (targetSize != this->TargetSize && !this->ResizeTarget(targetSize, error))
  {
    return false;
  }
  this->ApplyCulling(cam);
  this->DrawTiles(cam, targetSize, image);
  return this->CheckGLError("Render", error);
}

void GLBackend::DrawTiles(const Camera& cam, int targetSize, uint32_t* image)
{
  const int R = cam.Resolution;
  double full[4][4];
  CameraMatrix(cam, full);
  const GLuint clearId = 0;
  const GLfloat clearDepth = 1.0f;
  this->gl.PixelStorei(GL_PACK_ROW_LENGTH, R);

  // Square tiles of at most targetSize pixels. Tile pixels [x0, x0 + w) map
  // to the full image's NDC sub-range [2 x0 / R - 1, 2 (x0 + w) / R - 1],
  // which the scale s = R / w and offset o = (R - 2 x0 - w) / w stretch to
  // [-1, 1], so each pixel centre lands where it does without tiling. With a
  // single tile s = 1 and o = 0.
  for (int y0 = 0; y0 < R; y0 += targetSize)
  {
    const int h = std::min(targetSize, R - y0);
    for (int x0 = 0; x0 < R; x0 += targetSize)
    {
      const int w = std::min(targetSize, R - x0);
      const double sx = static_cast<double>(R) / w, ox = static_cast<double>(R - 2 * x0 - w) / w;
      const double sy = static_cast<double>(R) / h, oy = static_cast<double>(R - 2 * y0 - h) / h;
      // Column-major float for GL; the tile transform acts on clip x, y as
      // x' = s x + o w_clip (it commutes with the perspective divide).
      GLfloat m[16];
      for (int c = 0; c < 4; ++c)
      {
        m[4 * c + 0] = static_cast<GLfloat>(sx * full[0][c] + ox * full[3][c]);
        m[4 * c + 1] = static_cast<GLfloat>(sy * full[1][c] + oy * full[3][c]);
        m[4 * c + 2] = static_cast<GLfloat>(full[2][c]);
        m[4 * c + 3] = static_cast<GLfloat>(full[3][c]);
      }
      this->gl.UniformMatrix4fv(this->MatrixLocation, 1, GL_FALSE, m);
      this->gl.Viewport(0, 0, w, h);
      this->gl.ClearBufferuiv(GL_COLOR, 0, &clearId);
      this->gl.ClearBufferfv(GL_DEPTH, 0, &clearDepth);
      if (this->VertexCount > 0)
      {
        this->gl.DrawArrays(GL_TRIANGLES, 0, this->VertexCount);
      }
      this->gl.ReadPixels(0, 0, w, h, GL_RED_INTEGER, GL_UNSIGNED_INT,
        image + static_cast<std::size_t>(y0) * R + x0);
    }
  }
}

void GLBackend::ReleaseGL()
{
  if (!this->Current)
  {
    return;
  }
  if (this->Loaded) // deleting the name 0 is a no-op
  {
    this->gl.DeleteFramebuffers(1, &this->Framebuffer);
    this->gl.DeleteRenderbuffers(1, &this->ColorBuffer);
    this->gl.DeleteRenderbuffers(1, &this->DepthBuffer);
    this->gl.DeleteBuffers(1, &this->VertexBuffer);
    this->gl.DeleteVertexArrays(1, &this->VertexArray);
    this->gl.DeleteProgram(this->Program);
  }
  this->Context->Release();
  this->Current = false;
}

} // namespace

std::unique_ptr<VisibilityBackend> CreateGLBackend(
  std::unique_ptr<GLContextProvider> context, std::string& error)
{
  auto backend = std::make_unique<GLBackend>(std::move(context));
  if (!backend->Initialize(error))
  {
    return nullptr;
  }
  return backend;
}

GLCulling GetGLCulling(const VisibilityBackend& backend)
{
  const auto* gl = dynamic_cast<const GLBackend*>(&backend);
  return gl ? gl->GetCulling() : GLCulling::None;
}

LoadedLibrary OpenLibrary(const char* variable, std::initializer_list<const char*> defaults)
{
  LoadedLibrary lib;
  const char* const forced = std::getenv(variable);
  std::vector<std::string> names;
  if (forced && *forced)
  {
    lib.Forced = true;
    names.emplace_back(forced);
  }
  else
  {
    names.assign(defaults.begin(), defaults.end());
  }
  for (const std::string& name : names)
  {
    lib.Handle = dlopen(name.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (lib.Handle)
    {
      lib.Name = name;
      return lib;
    }
    const char* why = dlerror();
    lib.Tried += (lib.Tried.empty() ? "" : ", ") + name;
    lib.Reasons += std::string(lib.Reasons.empty() ? "" : "; ") + (why ? why : name + ": not found");
  }
  return lib;
}

} // namespace itao
