// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoEmbreeBackend.cxx
 * @brief Embree 3 visibility backend: one primary ray through each pixel
 *        centre, traced in packets by a small persistent thread pool.
 */
#include "itaoVisibility.h"
#include "itaoEmbreeUtilities.h"
#include "itaoParallel.h"

#include <embree3/rtcore.h>

#include <emmintrin.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <exception>
#include <functional>
#include <limits>
#include <mutex>
#include <thread>
#include <system_error>
#include <vector>

namespace itao
{
namespace
{

/// Sets flush-to-zero and denormals-are-zero for the calling thread (Embree's
/// recommendation for tracing speed) and restores the old mode on destruction.
class ScopedDenormalsOff
{
public:
  ScopedDenormalsOff()
    : Saved(_mm_getcsr())
  {
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
  }
  ~ScopedDenormalsOff() { _mm_setcsr(this->Saved); }
  ScopedDenormalsOff(const ScopedDenormalsOff&) = delete;
  ScopedDenormalsOff& operator=(const ScopedDenormalsOff&) = delete;

private:
  unsigned int Saved;
};

/// Intersection filter that rejects back-facing hits (the ray goes on).
/// Embree's Ng is (v1 - v0) x (v2 - v0), so a hit is front-facing in our
/// convention ((b - a) x (c - a)) . d < 0 iff Ng . d < 0. Edge-on hits are
/// rejected too.
void CullBackFaces(const RTCFilterFunctionNArguments* args)
{
  for (unsigned int i = 0; i < args->N; ++i)
  {
    if (args->valid[i] == 0)
    {
      continue;
    }
    const float ngDotD =
      RTCHitN_Ng_x(args->hit, args->N, i) * RTCRayN_dir_x(args->ray, args->N, i) +
      RTCHitN_Ng_y(args->hit, args->N, i) * RTCRayN_dir_y(args->ray, args->N, i) +
      RTCHitN_Ng_z(args->hit, args->N, i) * RTCRayN_dir_z(args->ray, args->N, i);
    if (!(ngDotD < 0.0f))
    {
      args->valid[i] = 0;
    }
  }
}

/// Square tiles of pixels handed out to the threads one at a time.
constexpr int TileSize = 16;
/// Packets of 16 rays (rtcIntersect16) cover 4x4 pixels.
constexpr int PacketWidth = 4;
constexpr int PacketHeight = 4;
constexpr int PacketSize = PacketWidth * PacketHeight;
static_assert(TileSize % PacketWidth == 0 && TileSize % PacketHeight == 0, "whole packets");
static_assert(PacketWidth == PacketHeight, "square blocks (GetBlockSize)");

class EmbreeBackend final : public VisibilityBackend
{
public:
  EmbreeBackend(int numberOfThreads)
    : Pool(numberOfThreads)
  {
  }

  ~EmbreeBackend() override
  {
    this->ReleaseScene();
    if (this->Device)
    {
      rtcReleaseDevice(this->Device);
    }
  }

  /**
   * Creates the device; returns false and fills `error` on failure. The
   * device gets no "threads=" setting: with TBB tasking Embree 3 turns it into
   * a process-wide tbb::global_control that would cap every other TBB user
   * (VTK's SMP tools in ParaView). Only the BVH build runs on Embree's (TBB)
   * threads; the tracing runs on the pool.
   */
  bool Initialize(std::string& error)
  {
    this->Device = rtcNewDevice(nullptr);
    if (!this->Device)
    {
      error = "Embree: rtcNewDevice failed (" + EmbreeErrorName(rtcGetDeviceError(nullptr)) + ")";
      return false;
    }
    rtcSetDeviceErrorFunction(this->Device, &EmbreeBackend::OnDeviceError, this);
    return true;
  }

  const char* GetName() const override { return "Embree"; }

  bool SetScene(const Scene& scene, bool cullBackFaces, std::string& error) override
  {
    this->ReleaseScene();
    const std::size_t numPoints = scene.GetNumberOfPoints();
    const std::size_t numTriangles = scene.GetNumberOfTriangles();
    if (scene.Points.size() % 3 != 0 || scene.Triangles.size() % 3 != 0)
    {
      error = "Embree: the scene's point or triangle array length is not a multiple of 3";
      return false;
    }
    // Triangle t is written as t + 1, and Embree counts in unsigned int.
    if (numTriangles >= std::numeric_limits<uint32_t>::max() ||
      numPoints >= std::numeric_limits<uint32_t>::max())
    {
      error = "Embree: the scene has too many triangles or points";
      return false;
    }
    for (const uint32_t index : scene.Triangles)
    {
      if (index >= numPoints)
      {
        error = "Embree: triangle point index " + std::to_string(index) + " out of range (" +
          std::to_string(numPoints) + " points)";
        return false;
      }
    }

    // The radius of the origin-centred ball holding every point: rays whose
    // line misses it cannot hit anything and are not traced.
    double radius2 = 0.0;
    for (std::size_t p = 0; p < numPoints; ++p)
    {
      const double x = scene.Points[3 * p], y = scene.Points[3 * p + 1],
                   z = scene.Points[3 * p + 2];
      const double r2 = x * x + y * y + z * z;
      if (std::isfinite(r2))
      {
        radius2 = std::max(radius2, r2);
      }
    }
    // A relative margin far above Embree's float epsilons.
    this->CullRadius2 = radius2 * (1.0 + 1e-4) + 1e-12;

    this->ClearDeviceError();
    this->SceneHandle = rtcNewScene(this->Device);
    if (!this->SceneHandle)
    {
      error = this->DeviceErrorMessage("rtcNewScene");
      return false;
    }
    // Watertight edges: a ray through a shared edge hits one of its
    // triangles. Without it closed meshes show about one pin hole per 512^2
    // view at 100k triangles; it costs about 10% of the tracing time.
    rtcSetSceneFlags(this->SceneHandle, RTC_SCENE_FLAG_ROBUST);
    if (numTriangles > 0)
    {
      RTCGeometry geometry = rtcNewGeometry(this->Device, RTC_GEOMETRY_TYPE_TRIANGLE);
      if (!geometry)
      {
        error = this->DeviceErrorMessage("rtcNewGeometry");
        this->ReleaseScene();
        return false;
      }
      // rtcSetNewGeometryBuffer pads the vertex buffer as Embree requires.
      auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry,
        RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), numPoints));
      auto* indices = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geometry,
        RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), numTriangles));
      if (!vertices || !indices)
      {
        rtcReleaseGeometry(geometry);
        error = this->DeviceErrorMessage("rtcSetNewGeometryBuffer");
        this->ReleaseScene();
        return false;
      }
      std::memcpy(vertices, scene.Points.data(), scene.Points.size() * sizeof(float));
      std::memcpy(indices, scene.Triangles.data(), scene.Triangles.size() * sizeof(uint32_t));
      if (cullBackFaces)
      {
        rtcSetGeometryIntersectFilterFunction(geometry, &CullBackFaces);
      }
      rtcCommitGeometry(geometry);
      // The scene holds its own reference to the geometry.
      rtcAttachGeometry(this->SceneHandle, geometry);
      rtcReleaseGeometry(geometry);
    }
    rtcCommitScene(this->SceneHandle);
    if (rtcGetDeviceError(this->Device) != RTC_ERROR_NONE)
    {
      error = this->DeviceErrorMessage("building the scene");
      this->ReleaseScene();
      return false;
    }
    return true;
  }

  bool Render(const Camera& cam, uint32_t* image, std::string& error) override
  {
    return this->RenderWithDepth(cam, image, nullptr, error);
  }

  bool ProvidesDepth() const override { return true; }

  bool RenderWithDepth(
    const Camera& cam, uint32_t* image, float* depth, std::string& error) override
  {
    return this->RenderFrame(cam, image, depth, nullptr, nullptr, error);
  }

  bool SharesThreads() const override { return true; }

  /// A block is one ray packet.
  int GetBlockSize() const override { return PacketWidth; }

  bool RenderWithDepthAndJob(const Camera& cam, uint32_t* image, float* depth,
    const std::function<void()>& job, const uint8_t* blocks, std::string& error) override
  {
    return this->RenderFrame(cam, image, depth, job ? &job : nullptr, blocks, error);
  }

private:
  /// Renders `cam`; `job`, when not null, runs as the first task a thread of
  /// the pool picks up; `blocks` as in RenderWithDepthAndJob.
  bool RenderFrame(const Camera& cam, uint32_t* image, float* depth,
    const std::function<void()>* job, const uint8_t* blocks, std::string& error)
  {
    auto fail = [&](std::string message) {
      if (job)
      {
        (*job)(); // the contract: the job runs whatever happens to the image
      }
      error = std::move(message);
      return false;
    };
    if (!this->SceneHandle)
    {
      return fail("Embree: Render called without a scene");
    }
    if (!image || cam.Resolution <= 0 || cam.Resolution > (1 << 15))
    {
      return fail("Embree: invalid image or resolution " + std::to_string(cam.Resolution));
    }
    if (!(cam.HalfExtent > 0.0) || !(cam.Near >= 0.0) || !(cam.Far > cam.Near) ||
      !std::isfinite(cam.HalfExtent) || !std::isfinite(cam.Far))
    {
      return fail("Embree: invalid camera (HalfExtent, Near or Far)");
    }

    const int R = cam.Resolution;
    // The traced columns of each row (the rest is background); the vectors
    // only grow, so steady-state rendering allocates nothing.
    if (this->SpanBegin.size() < static_cast<std::size_t>(R))
    {
      this->SpanBegin.resize(R);
      this->SpanEnd.resize(R);
    }
    for (int j = 0; j < R; ++j)
    {
      this->RowSpan(cam, j, this->SpanBegin[j], this->SpanEnd[j]);
    }

    Frame frame;
    frame.Backend = this;
    frame.Image = image;
    frame.Depth = depth;
    frame.Resolution = R;
    frame.TilesPerRow = (R + TileSize - 1) / TileSize;
    frame.NumberOfTiles = frame.TilesPerRow * frame.TilesPerRow;
    frame.Orthographic = cam.Proj == Projection::Orthographic;
    frame.Near = static_cast<float>(cam.Near);
    frame.Far = static_cast<float>(cam.Far);
    for (int k = 0; k < 3; ++k)
    {
      frame.Eye[k] = static_cast<float>(cam.Eye[k]);
      frame.Forward[k] = static_cast<float>(cam.Forward[k]);
      frame.Right[k] = static_cast<float>(cam.HalfExtent * cam.Right[k]);
      frame.Up[k] = static_cast<float>(cam.HalfExtent * cam.Up[k]);
    }
    frame.NextTile.store(0, std::memory_order_relaxed);
    frame.Blocks = blocks;
    frame.BlocksPerRow = (R + PacketWidth - 1) / PacketWidth;
    frame.Job = job;
    frame.JobTaken.store(false, std::memory_order_relaxed);
    frame.CallerMode = _mm_getcsr();

    {
      ScopedDenormalsOff denormals;
      this->Pool.Run([&frame](int) {
        ScopedDenormalsOff tracingMode;
        EmbreeBackend::RenderTiles(&frame);
      });
    }
    if (frame.JobFailure)
    {
      std::rethrow_exception(frame.JobFailure);
    }
    return true;
  }

  /// One Render call's data, shared by the threads.
  struct Frame
  {
    EmbreeBackend* Backend;
    uint32_t* Image;
    float* Depth; ///< null: no depth image
    int Resolution;
    int TilesPerRow;
    int NumberOfTiles;
    bool Orthographic;
    float Near, Far;
    /// Eye, Forward, and Right and Up scaled by HalfExtent.
    float Eye[3], Forward[3], Right[3], Up[3];
    std::atomic<int> NextTile;
    /// One byte per packet: 0 = not traced (null: all traced).
    const uint8_t* Blocks;
    int BlocksPerRow;
    /// The caller's job (or null), taken by the first thread that starts,
    /// run in the caller's floating-point mode; what it threw.
    const std::function<void()>* Job;
    std::atomic<bool> JobTaken;
    unsigned int CallerMode;
    std::exception_ptr JobFailure;
  };

  /**
   * The columns [begin, end) of row j whose rays may hit the scene: those whose
   * line passes within the ball of radius^2 CullRadius2 around the origin. The
   * squared distance of the origin to the line of (o, d) is |o x d|^2 / |d|^2,
   * and along a row it is a quadratic in the pixel's x; the span is the
   * interval where that quadratic is <= 0. When the set is not an interval
   * (e.g. the eye inside the ball) the whole row is traced.
   */
  void RowSpan(const Camera& cam, int j, int& begin, int& end) const
  {
    const int R = cam.Resolution;
    double right[3], up[3];
    for (int k = 0; k < 3; ++k)
    {
      right[k] = cam.HalfExtent * cam.Right[k];
      up[k] = cam.HalfExtent * cam.Up[k];
    }
    const double y = (2.0 * j + 1.0) / R - 1.0;
    const double r2 = this->CullRadius2;
    auto dot = [](const double* a, const double* b) {
      return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    };
    auto cross = [](const double* a, const double* b, double* c) {
      c[0] = a[1] * b[2] - a[2] * b[1];
      c[1] = a[2] * b[0] - a[0] * b[2];
      c[2] = a[0] * b[1] - a[1] * b[0];
    };
    // q(x) = qa x^2 + qb x + qc <= 0 on the pixels that may see the scene.
    double qa, qb, qc;
    bool interval;
    if (cam.Proj == Projection::Orthographic)
    {
      // o = P + x B, d = Forward: |o x d|^2 <= r2 |d|^2.
      double p[3], pf[3], bf[3];
      for (int k = 0; k < 3; ++k)
      {
        p[k] = cam.Eye[k] + y * up[k];
      }
      cross(p, cam.Forward, pf);
      cross(right, cam.Forward, bf);
      qa = dot(bf, bf);
      qb = 2.0 * dot(pf, bf);
      qc = dot(pf, pf) - r2 * dot(cam.Forward, cam.Forward);
      interval = qa > 0.0;
    }
    else
    {
      // o = Eye, d = A + x B: (|E|^2 - r2) |d|^2 - (E . d)^2 <= 0.
      double a[3];
      for (int k = 0; k < 3; ++k)
      {
        a[k] = cam.Forward[k] + y * up[k];
      }
      const double e2 = dot(cam.Eye, cam.Eye) - r2;
      const double ea = dot(cam.Eye, a), eb = dot(cam.Eye, right);
      qa = e2 * dot(right, right) - eb * eb;
      qb = 2.0 * (e2 * dot(a, right) - ea * eb);
      qc = e2 * dot(a, a) - ea * ea;
      interval = e2 > 0.0 && qa > 0.0;
    }
    if (!interval)
    {
      begin = 0;
      end = R;
      return;
    }
    const double disc = qb * qb - 4.0 * qa * qc;
    if (!(disc >= 0.0))
    {
      begin = end = 0;
      return;
    }
    const double s = std::sqrt(disc);
    const double x0 = (-qb - s) / (2.0 * qa), x1 = (-qb + s) / (2.0 * qa);
    // Pixel i has x = (2 i + 1) / R - 1, i.e. i = (x + 1) R / 2 - 1/2.
    const double i0 = std::ceil((x0 + 1.0) * 0.5 * R - 0.5);
    const double i1 = std::floor((x1 + 1.0) * 0.5 * R - 0.5);
    begin = static_cast<int>(std::max(0.0, std::min(i0, static_cast<double>(R))));
    end = static_cast<int>(std::max(0.0, std::min(i1 + 1.0, static_cast<double>(R))));
    end = std::max(begin, end);
  }

  static void RenderTiles(void* data)
  {
    Frame& f = *static_cast<Frame*>(data);
    f.Backend->RenderTilesImpl(f);
  }

  void RenderTilesImpl(Frame& f) const
  {
    if (f.Job && !f.JobTaken.exchange(true, std::memory_order_relaxed))
    {
      // The thread's flush-to-zero mode for tracing, the caller's for the
      // job, so that its results do not depend on which thread ran it.
      const unsigned int tracingMode = _mm_getcsr();
      _mm_setcsr(f.CallerMode);
      try
      {
        (*f.Job)();
      }
      catch (...)
      {
        f.JobFailure = std::current_exception();
      }
      _mm_setcsr(tracingMode);
    }
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    const int R = f.Resolution;
    const float invR = 1.0f / static_cast<float>(R);

    // Every lane is initialised (Embree's coherent path reads invalid lanes
    // too); the fields Embree never writes are set once.
    alignas(64) RTCRayHit16 packet;
    alignas(64) int valid[PacketSize];
    // The constant part of the rays: the direction (orthographic) or the
    // origin (perspective). The varying part is base + x Right + y Up.
    float(*fixed)[16] = f.Orthographic ? &packet.ray.dir_x : &packet.ray.org_x;
    float(*varying)[16] = f.Orthographic ? &packet.ray.org_x : &packet.ray.dir_x;
    const float* fixedValue = f.Orthographic ? f.Forward : f.Eye;
    const float* base = f.Orthographic ? f.Eye : f.Forward;
    for (int r = 0; r < PacketSize; ++r)
    {
      for (int k = 0; k < 3; ++k)
      {
        fixed[k][r] = fixedValue[k];
      }
      packet.ray.tnear[r] = f.Near;
      packet.ray.time[r] = 0.0f;
      packet.ray.mask[r] = ~0u;
      packet.ray.id[r] = static_cast<unsigned int>(r);
      packet.ray.flags[r] = 0;
      packet.hit.instID[0][r] = RTC_INVALID_GEOMETRY_ID;
    }

    const __m128i lane = _mm_set_epi32(3, 2, 1, 0);
    const __m128i allOnes = _mm_set1_epi32(-1);
    const __m128 invRv = _mm_set1_ps(invR);
    const __m128 one = _mm_set1_ps(1.0f);
    const __m128 far = _mm_set1_ps(f.Far);
    const int* spanBegin = this->SpanBegin.data();
    const int* spanEnd = this->SpanEnd.data();

    for (int tile = f.NextTile.fetch_add(1, std::memory_order_relaxed); tile < f.NumberOfTiles;
         tile = f.NextTile.fetch_add(1, std::memory_order_relaxed))
    {
      const int i0 = (tile % f.TilesPerRow) * TileSize;
      const int j0 = (tile / f.TilesPerRow) * TileSize;
      const int i1 = std::min(i0 + TileSize, R);
      const int j1 = std::min(j0 + TileSize, R);
      for (int pj = j0; pj < j1; pj += PacketHeight)
      {
        const int rows = std::min(PacketHeight, j1 - pj);
        for (int pi = i0; pi < i1; pi += PacketWidth)
        {
          // Lane r is pixel (pi + r % 4, pj + r / 4): each packet row is one
          // SSE vector. A lane is valid when its pixel is in its row's span.
          const __m128i column = _mm_add_epi32(_mm_set1_epi32(pi), lane);
          __m128i any = _mm_setzero_si128();
          for (int q = 0; q < PacketHeight; ++q)
          {
            __m128i rowValid = _mm_setzero_si128();
            if (q < rows)
            {
              rowValid =
                _mm_andnot_si128(_mm_cmpgt_epi32(_mm_set1_epi32(spanBegin[pj + q]), column),
                  _mm_cmpgt_epi32(_mm_set1_epi32(spanEnd[pj + q]), column));
            }
            _mm_store_si128(reinterpret_cast<__m128i*>(valid + 4 * q), rowValid);
            any = _mm_or_si128(any, rowValid);
          }
          const bool traced = _mm_movemask_epi8(any) != 0 &&
            (!f.Blocks || f.Blocks[(pj / PacketHeight) * f.BlocksPerRow + pi / PacketWidth]);
          if (traced)
          {
            const __m128 x = _mm_sub_ps(
              _mm_mul_ps(_mm_cvtepi32_ps(_mm_add_epi32(_mm_add_epi32(column, column),
                           _mm_set1_epi32(1))),
                invRv),
              one);
            for (int q = 0; q < PacketHeight; ++q)
            {
              const float y = static_cast<float>(2 * (pj + q) + 1) * invR - 1.0f;
              for (int k = 0; k < 3; ++k)
              {
                const __m128 rowBase = _mm_set1_ps(base[k] + y * f.Up[k]);
                _mm_store_ps(varying[k] + 4 * q,
                  _mm_add_ps(rowBase, _mm_mul_ps(x, _mm_set1_ps(f.Right[k]))));
              }
              _mm_store_ps(packet.ray.tfar + 4 * q, far);
              _mm_store_si128(reinterpret_cast<__m128i*>(packet.hit.geomID + 4 * q), allOnes);
            }
            rtcIntersect16(valid, this->SceneHandle, &context, &packet);
          }
          // Every pixel of the packet is written: primID + 1 where a valid
          // lane hit, else background.
          for (int q = 0; q < rows; ++q)
          {
            __m128i ids = _mm_setzero_si128();
            if (traced)
            {
              const __m128i hit = _mm_andnot_si128(
                _mm_cmpeq_epi32(
                  _mm_load_si128(reinterpret_cast<const __m128i*>(packet.hit.geomID + 4 * q)),
                  allOnes),
                _mm_load_si128(reinterpret_cast<const __m128i*>(valid + 4 * q)));
              ids = _mm_and_si128(hit,
                _mm_sub_epi32(
                  _mm_load_si128(reinterpret_cast<const __m128i*>(packet.hit.primID + 4 * q)),
                  allOnes));
            }
            uint32_t* out = f.Image + static_cast<std::size_t>(pj + q) * R + pi;
            if (pi + PacketWidth <= R)
            {
              _mm_storeu_si128(reinterpret_cast<__m128i*>(out), ids);
            }
            else
            {
              alignas(16) uint32_t tmp[PacketWidth];
              _mm_store_si128(reinterpret_cast<__m128i*>(tmp), ids);
              std::copy(tmp, tmp + (R - pi), out);
            }
            if (f.Depth && traced)
            {
              // tfar is the depth along Forward (the rays' directions have a
              // Forward component of 1); negated where Ng . d >= 0 (back face).
              const __m128 ngd = _mm_add_ps(
                _mm_add_ps(_mm_mul_ps(_mm_load_ps(packet.hit.Ng_x + 4 * q),
                             _mm_load_ps(packet.ray.dir_x + 4 * q)),
                  _mm_mul_ps(_mm_load_ps(packet.hit.Ng_y + 4 * q),
                    _mm_load_ps(packet.ray.dir_y + 4 * q))),
                _mm_mul_ps(_mm_load_ps(packet.hit.Ng_z + 4 * q),
                  _mm_load_ps(packet.ray.dir_z + 4 * q)));
              const __m128 t = _mm_load_ps(packet.ray.tfar + 4 * q);
              const __m128 back = _mm_cmpge_ps(ngd, _mm_setzero_ps());
              const __m128 signedDepth =
                _mm_xor_ps(t, _mm_and_ps(back, _mm_set1_ps(-0.0f)));
              float* depthOut = f.Depth + static_cast<std::size_t>(pj + q) * R + pi;
              if (pi + PacketWidth <= R)
              {
                _mm_storeu_ps(depthOut, signedDepth);
              }
              else
              {
                alignas(16) float tmp[PacketWidth];
                _mm_store_ps(tmp, signedDepth);
                std::copy(tmp, tmp + (R - pi), depthOut);
              }
            }
          }
        }
      }
    }
  }

  void ReleaseScene()
  {
    if (this->SceneHandle)
    {
      rtcReleaseScene(this->SceneHandle);
      this->SceneHandle = nullptr;
    }
  }


  /// Records Embree's messages (may be called from Embree's build threads).
  static void OnDeviceError(void* userPtr, RTCError code, const char* message)
  {
    auto* self = static_cast<EmbreeBackend*>(userPtr);
    std::lock_guard<std::mutex> lock(self->ErrorMutex);
    if (!self->LastError.empty())
    {
      self->LastError += "; ";
    }
    self->LastError += EmbreeErrorName(code);
    if (message && *message)
    {
      self->LastError += std::string(": ") + message;
    }
  }

  void ClearDeviceError()
  {
    rtcGetDeviceError(this->Device); // resets the device's error code
    std::lock_guard<std::mutex> lock(this->ErrorMutex);
    this->LastError.clear();
  }

  std::string DeviceErrorMessage(const char* what)
  {
    std::lock_guard<std::mutex> lock(this->ErrorMutex);
    return std::string("Embree: ") + what + " failed" +
      (this->LastError.empty() ? std::string() : " (" + this->LastError + ")");
  }

  ThreadPool Pool;
  RTCDevice Device = nullptr;
  RTCScene SceneHandle = nullptr;
  double CullRadius2 = 0.0;
  std::vector<int> SpanBegin, SpanEnd;
  std::mutex ErrorMutex;
  std::string LastError;
};

} // namespace

std::unique_ptr<VisibilityBackend> CreateEmbreeBackend(int numberOfThreads, std::string& error)
{
  if (numberOfThreads < 0)
  {
    error = "Embree: negative number of threads";
    return nullptr;
  }
  if (numberOfThreads == 0)
  {
    numberOfThreads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  }
  std::unique_ptr<EmbreeBackend> backend;
  try
  {
    backend = std::make_unique<EmbreeBackend>(numberOfThreads);
  }
  catch (const std::system_error& e)
  {
    error = std::string("Embree: cannot start the tracing threads: ") + e.what();
    return nullptr;
  }
  if (!backend->Initialize(error))
  {
    return nullptr;
  }
  return backend;
}

} // namespace itao
