// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoEmbreeBackend.cxx
 * @brief Embree 3 visibility backend: one primary ray through each pixel
 *        centre, traced in packets by a small persistent thread pool.
 */
#include "itaoVisibility.h"
#include "itaoEmbreeScene.h"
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

/// The squared radius, with a margin, of the origin-centred ball holding
/// every finite point: rays whose line misses it cannot hit anything and are
/// not traced.
double CullRadius2Of(const Scene& scene)
{
  double radius2 = 0.0;
  for (std::size_t p = 0; p < scene.GetNumberOfPoints(); ++p)
  {
    const double x = scene.Points[3 * p], y = scene.Points[3 * p + 1], z = scene.Points[3 * p + 2];
    const double r2 = x * x + y * y + z * z;
    if (std::isfinite(r2))
    {
      radius2 = std::max(radius2, r2);
    }
  }
  // A relative margin far above Embree's float epsilons.
  return radius2 * (1.0 + 1e-4) + 1e-12;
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
    , Embree("Embree: ")
  {
  }

  /// Creates the device (see EmbreeScene::CreateDevice: only the BVH build
  /// runs on Embree's threads, the tracing runs on the pool); returns false
  /// and fills `error` on failure.
  bool Initialize(std::string& error) { return this->Embree.CreateDevice(error); }

  const char* GetName() const override { return "Embree"; }

  bool SetScene(const Scene& scene, bool cullBackFaces, std::string& error) override
  {
    if (!this->Embree.Build(scene, cullBackFaces ? &CullBackFaces : nullptr, error))
    {
      return false;
    }
    this->CullRadius2 = CullRadius2Of(scene);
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
    if (!this->Embree.GetScene())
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

  /// Runs the caller's job if this thread is the first to take it, in the
  /// caller's floating-point mode (the thread's own for tracing), so that its
  /// results do not depend on which thread ran it; keeps what it threw.
  static void RunCallerJob(Frame& f)
  {
    if (!f.Job || f.JobTaken.exchange(true, std::memory_order_relaxed))
    {
      return;
    }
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

  /// The part of a packet's rays that changes from packet to packet: the
  /// origins (orthographic) or the directions (perspective) are
  /// Base + x Right + y Up.
  struct VaryingRays
  {
    float (*Varying)[16];
    const float* Base;
  };

  /**
   * Initialises every lane of `packet` (Embree's coherent path reads invalid
   * lanes too): the fields Embree never writes, and the constant part of the
   * rays, the direction (orthographic) or the origin (perspective).
   */
  static VaryingRays InitializePacket(const Frame& f, RTCRayHit16& packet)
  {
    float(*fixed)[16] = f.Orthographic ? &packet.ray.dir_x : &packet.ray.org_x;
    const float* fixedValue = f.Orthographic ? f.Forward : f.Eye;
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
    return { f.Orthographic ? &packet.ray.org_x : &packet.ray.dir_x,
      f.Orthographic ? f.Eye : f.Forward };
  }

  /**
   * The valid lanes of the packet at pixel (pi, pj) with `rows` rows: lane r
   * is pixel (pi + r % 4, pj + r / 4), each packet row one SSE vector, valid
   * when its pixel is in its row's span. Returns whether the packet is traced:
   * a lane is valid and the packet's block is asked for.
   */
  bool PacketLanes(const Frame& f, int pi, int pj, int rows, int* valid) const
  {
    const __m128i column = _mm_add_epi32(_mm_set1_epi32(pi), _mm_set_epi32(3, 2, 1, 0));
    __m128i any = _mm_setzero_si128();
    for (int q = 0; q < PacketHeight; ++q)
    {
      __m128i rowValid = _mm_setzero_si128();
      if (q < rows)
      {
        rowValid =
          _mm_andnot_si128(_mm_cmpgt_epi32(_mm_set1_epi32(this->SpanBegin[pj + q]), column),
            _mm_cmpgt_epi32(_mm_set1_epi32(this->SpanEnd[pj + q]), column));
      }
      _mm_store_si128(reinterpret_cast<__m128i*>(valid + 4 * q), rowValid);
      any = _mm_or_si128(any, rowValid);
    }
    return _mm_movemask_epi8(any) != 0 &&
      (!f.Blocks || f.Blocks[(pj / PacketHeight) * f.BlocksPerRow + pi / PacketWidth]);
  }

  /// Sets the rays of the packet at pixel (pi, pj) and traces it.
  void TracePacket(const Frame& f, int pi, int pj, const VaryingRays& rays, RTCRayHit16& packet,
    const int* valid, RTCIntersectContext& context) const
  {
    const int R = f.Resolution;
    const float invR = 1.0f / static_cast<float>(R);
    const __m128i column = _mm_add_epi32(_mm_set1_epi32(pi), _mm_set_epi32(3, 2, 1, 0));
    const __m128 x = _mm_sub_ps(
      _mm_mul_ps(
        _mm_cvtepi32_ps(_mm_add_epi32(_mm_add_epi32(column, column), _mm_set1_epi32(1))),
        _mm_set1_ps(invR)),
      _mm_set1_ps(1.0f));
    for (int q = 0; q < PacketHeight; ++q)
    {
      const float y = static_cast<float>(2 * (pj + q) + 1) * invR - 1.0f;
      for (int k = 0; k < 3; ++k)
      {
        const __m128 rowBase = _mm_set1_ps(rays.Base[k] + y * f.Up[k]);
        _mm_store_ps(rays.Varying[k] + 4 * q,
          _mm_add_ps(rowBase, _mm_mul_ps(x, _mm_set1_ps(f.Right[k]))));
      }
      _mm_store_ps(packet.ray.tfar + 4 * q, _mm_set1_ps(f.Far));
      _mm_store_si128(reinterpret_cast<__m128i*>(packet.hit.geomID + 4 * q), _mm_set1_epi32(-1));
    }
    rtcIntersect16(valid, this->Embree.GetScene(), &context, &packet);
  }

  /// The first PacketWidth (fewer at the right edge) values of `v` to `out`.
  static void StoreRow(uint32_t* out, __m128i v, int count)
  {
    if (count >= PacketWidth)
    {
      _mm_storeu_si128(reinterpret_cast<__m128i*>(out), v);
    }
    else
    {
      alignas(16) uint32_t tmp[PacketWidth];
      _mm_store_si128(reinterpret_cast<__m128i*>(tmp), v);
      std::copy(tmp, tmp + count, out);
    }
  }

  static void StoreRow(float* out, __m128 v, int count)
  {
    if (count >= PacketWidth)
    {
      _mm_storeu_ps(out, v);
    }
    else
    {
      alignas(16) float tmp[PacketWidth];
      _mm_store_ps(tmp, v);
      std::copy(tmp, tmp + count, out);
    }
  }

  /**
   * Writes every pixel of the packet at (pi, pj): primID + 1 where a valid
   * lane hit, else background; with a depth image the depth along Forward
   * (tfar: the rays' directions have a Forward component of 1), negated
   * where Ng . d >= 0 (a back face).
   */
  static void WritePacket(const Frame& f, int pi, int pj, int rows, bool traced,
    const RTCRayHit16& packet, const int* valid)
  {
    const int R = f.Resolution;
    const __m128i allOnes = _mm_set1_epi32(-1);
    for (int q = 0; q < rows; ++q)
    {
      __m128i ids = _mm_setzero_si128();
      if (traced)
      {
        const __m128i hit = _mm_andnot_si128(
          _mm_cmpeq_epi32(
            _mm_load_si128(reinterpret_cast<const __m128i*>(packet.hit.geomID + 4 * q)), allOnes),
          _mm_load_si128(reinterpret_cast<const __m128i*>(valid + 4 * q)));
        ids = _mm_and_si128(hit,
          _mm_sub_epi32(
            _mm_load_si128(reinterpret_cast<const __m128i*>(packet.hit.primID + 4 * q)), allOnes));
      }
      const std::size_t at = static_cast<std::size_t>(pj + q) * R + pi;
      StoreRow(f.Image + at, ids, R - pi);
      if (f.Depth && traced)
      {
        const __m128 ngd = _mm_add_ps(
          _mm_add_ps(
            _mm_mul_ps(_mm_load_ps(packet.hit.Ng_x + 4 * q), _mm_load_ps(packet.ray.dir_x + 4 * q)),
            _mm_mul_ps(_mm_load_ps(packet.hit.Ng_y + 4 * q), _mm_load_ps(packet.ray.dir_y + 4 * q))),
          _mm_mul_ps(_mm_load_ps(packet.hit.Ng_z + 4 * q), _mm_load_ps(packet.ray.dir_z + 4 * q)));
        const __m128 t = _mm_load_ps(packet.ray.tfar + 4 * q);
        const __m128 back = _mm_cmpge_ps(ngd, _mm_setzero_ps());
        StoreRow(f.Depth + at, _mm_xor_ps(t, _mm_and_ps(back, _mm_set1_ps(-0.0f))), R - pi);
      }
    }
  }

  /// A thread's share of a frame: the caller's job if it takes it, then
  /// tiles from the frame's counter until none is left, packet by packet.
  void RenderTilesImpl(Frame& f) const
  {
    RunCallerJob(f);
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    const int R = f.Resolution;
    alignas(64) RTCRayHit16 packet;
    alignas(64) int valid[PacketSize];
    const VaryingRays rays = InitializePacket(f, packet);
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
          const bool traced = this->PacketLanes(f, pi, pj, rows, valid);
          if (traced)
          {
            this->TracePacket(f, pi, pj, rays, packet, valid, context);
          }
          WritePacket(f, pi, pj, rows, traced, packet, valid);
        }
      }
    }
  }

  ThreadPool Pool;
  EmbreeScene Embree;
  double CullRadius2 = 0.0;
  std::vector<int> SpanBegin, SpanEnd;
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
