// SPDX-License-Identifier: BSD-3-Clause
// On-demand check (issue 6): ids of a scene with more than 2^24 triangles stay
// exact on both backends. Too slow and too big for CI (18 million triangles,
// ~0.4 GB of scene, an Embree BVH of a few GB), so it lives with the
// benchmarks:
//   cmake -DITAO_BUILD_BENCHMARKS=ON ... && ninja itao_large_ids && bin/itao_large_ids [N]
//
// The scene is an N x N grid of quads split into two triangles each
// (2 N^2 triangles, N = 3000 by default: 18,000,000 > 2^24 = 16,777,216) in the
// plane z = 0, stored in a scrambled order (location = t * P mod T) so that the
// ids above 2^24 are spread over the whole grid. One orthographic view from +z
// at resolution 512; for every pixel whose centre falls on the grid, the
// triangle under the centre is computed analytically and must be the id in
// the image, or (rasterisation: OSMesa snaps vertices to 1/256 pixel, which
// is 3% of a grid cell here) the id of a neighbouring triangle. Any other id
// is an id error (e.g. a float round trip above 2^24). Pixel centres within
// 1e-5 grid cells of an edge are ambiguous and not counted. Exit status 0 iff
// no backend returned a foreign id, and some pixels had ids > 2^24.
#include "itaoBackendFactory.h"
#include "itaoTypes.h"
#include "itaoVisibility.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

int main(int argc, char** argv)
{
  const long long N = argc > 1 ? std::atoll(argv[1]) : 3000;
  const uint64_t T = 2ull * N * N;
  const uint64_t P = 2654435761ull % T | 1ull; // odd; made coprime below
  uint64_t stride = P;
  auto gcd = [](uint64_t a, uint64_t b) {
    while (b)
    {
      const uint64_t t = a % b;
      a = b;
      b = t;
    }
    return a;
  };
  while (gcd(stride, T) != 1)
  {
    stride += 2;
  }
  const double lo = -0.7, h = 1.4 / N;
  itao::Scene scene;
  scene.Points.resize(3 * (N + 1) * (N + 1));
  for (long long j = 0; j <= N; ++j)
  {
    for (long long i = 0; i <= N; ++i)
    {
      float* p = &scene.Points[3 * (j * (N + 1) + i)];
      p[0] = static_cast<float>(lo + h * i);
      p[1] = static_cast<float>(lo + h * j);
      p[2] = 0.0f;
    }
  }
  // Triangle t sits at grid location L = t * stride mod T: quad L / 2, half L % 2.
  scene.Triangles.resize(3 * T);
  std::vector<uint32_t> idAt(T); // location -> triangle index
  for (uint64_t t = 0; t < T; ++t)
  {
    const uint64_t L = (t * stride) % T;
    idAt[L] = static_cast<uint32_t>(t);
    const uint64_t q = L / 2, i = q % N, j = q / N;
    const uint32_t a = static_cast<uint32_t>(j * (N + 1) + i), b = a + 1,
                   c = static_cast<uint32_t>(b + N + 1), d = static_cast<uint32_t>(a + N + 1);
    uint32_t* tri = &scene.Triangles[3 * t];
    if (L % 2 == 0)
    { // lower right half: a b c (below the diagonal a-c)
      tri[0] = a;
      tri[1] = b;
      tri[2] = c;
    }
    else
    { // upper left half: a c d
      tri[0] = a;
      tri[1] = c;
      tri[2] = d;
    }
  }
  std::printf("grid %lld x %lld: %llu triangles (2^24 = %u)\n", N, N,
    static_cast<unsigned long long>(T), 1u << 24);

  const int R = 512;
  const double dir[3] = { 0, 0, 1 };
  const itao::Camera cam = itao::MakeCamera(dir, 3.0, itao::Projection::Orthographic, R);
  int failures = 0;
  for (const itao::BackendKind kind : { itao::BackendKind::OSMesa, itao::BackendKind::Embree })
  {
    std::string error;
    auto backend = itao::CreateBackend(kind, 0, error);
    const char* name = itao::BackendKindName(kind);
    if (!backend)
    {
      std::printf("%s: unavailable: %s\n", name, error.c_str());
      ++failures;
      continue;
    }
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<uint32_t> image(static_cast<std::size_t>(R) * R);
    if (!backend->SetScene(scene, false, error) || !backend->Render(cam, image.data(), error))
    {
      std::printf("%s: %s\n", name, error.c_str());
      ++failures;
      continue;
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    long long checked = 0, high = 0, wrong = 0, near = 0, ambiguous = 0;
    for (int jy = 0; jy < R; ++jy)
    {
      for (int ix = 0; ix < R; ++ix)
      {
        const double x = 2.0 * (ix + 0.5) / R - 1.0, y = 2.0 * (jy + 0.5) / R - 1.0;
        double w[2];
        for (int k = 0; k < 2; ++k)
        {
          w[k] = cam.Eye[k] + x * cam.HalfExtent * cam.Right[k] + y * cam.HalfExtent * cam.Up[k];
        }
        const double u = (w[0] - lo) / h, v = (w[1] - lo) / h;
        const uint32_t got = image[static_cast<std::size_t>(jy) * R + ix];
        if (u <= 0 || v <= 0 || u >= N || v >= N)
        {
          continue;
        }
        const double fu = u - std::floor(u), fv = v - std::floor(v);
        const double eps = 1e-5;
        if (fu < eps || fu > 1 - eps || fv < eps || fv > 1 - eps || std::fabs(fu - fv) < eps)
        {
          ++ambiguous;
          continue;
        }
        const uint64_t q = static_cast<uint64_t>(std::floor(v)) * N + static_cast<uint64_t>(std::floor(u));
        const uint64_t L = 2 * q + (fv > fu ? 1 : 0);
        const uint32_t expected = idAt[L] + 1;
        ++checked;
        high += expected - 1 >= (1u << 24);
        if (got != expected)
        {
          // A triangle next to the expected one is rasterisation (OSMesa snaps
          // vertices to 1/256 pixel, 3% of a grid cell here); any other id is
          // an id error.
          bool neighbour = false;
          if (got >= 1 && got <= T)
          {
            const uint64_t gl = ((got - 1) * stride) % T, gq = gl / 2;
            const long long di = static_cast<long long>(gq % N) - static_cast<long long>(std::floor(u));
            const long long dj = static_cast<long long>(gq / N) - static_cast<long long>(std::floor(v));
            neighbour = std::llabs(di) <= 1 && std::llabs(dj) <= 1;
          }
          if (neighbour)
          {
            ++near;
            continue;
          }
          if (wrong < 5)
          {
            std::printf("  %s pixel (%d, %d): id %u, expected %u\n", name, ix, jy, got, expected);
          }
          ++wrong;
        }
      }
    }
    std::printf("%s: scene + render %.1f s; %lld pixels checked (%lld with id > 2^24): %lld exact, "
                "%lld a neighbouring triangle (rasterisation), %lld foreign ids; %lld ambiguous\n",
      name, seconds, checked, high, checked - near - wrong, near, wrong, ambiguous);
    failures += wrong > 0 || high == 0 || checked == 0;
  }
  std::printf(failures ? "FAILED\n" : "OK: ids exact above 2^24 on both backends\n");
  return failures ? 1 : 0;
}
