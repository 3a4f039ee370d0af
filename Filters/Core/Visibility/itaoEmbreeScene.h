// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoEmbreeScene.h
 * @brief An Embree 3 device and the scene of one triangle geometry built from
 *        an itao::Scene, both released by the destructor (internal to Core).
 */
#ifndef itaoEmbreeScene_h
#define itaoEmbreeScene_h

#include "itaoTypes.h"

#include <embree3/rtcore.h>

#include <mutex>
#include <string>

namespace itao
{

/**
 * Owns one Embree device and at most one committed scene on it. The device
 * is created once (CreateDevice) and serves every Build; each Build releases
 * the previous scene. Error messages start with the `prefix` given to the
 * constructor ("Embree: ", "ClassicAO: Embree ") and end with what the device
 * reported (its error callback's messages, else rtcGetDeviceError's code).
 * Build and ReleaseScene must not run while another thread traces the scene.
 */
class EmbreeScene
{
public:
  explicit EmbreeScene(std::string prefix);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  /**
   * Creates the device with the default configuration: no "threads=" setting,
   * since with TBB tasking Embree 3 turns it into a process-wide
   * tbb::global_control that would cap every other TBB user (VTK's SMP tools
   * in ParaView). Returns false and fills `error` on failure.
   */
  bool CreateDevice(std::string& error);

  /**
   * Releases the current scene, checks `scene` (ValidateScene) and builds a
   * robust (watertight) scene of one triangle geometry holding a copy of its
   * points and triangles; no geometry when it has no triangles. `filter`, when
   * not null, is the geometry's intersection filter. Returns false, fills
   * `error` and holds no scene on failure.
   */
  bool Build(const Scene& scene, RTCFilterFunctionN filter, std::string& error);

  /// Releases the scene (the device stays).
  void ReleaseScene();

  /// The committed scene, or null.
  RTCScene GetScene() const { return this->SceneHandle; }

private:
  bool AttachTriangles(const Scene& scene, RTCFilterFunctionN filter, std::string& error);
  static void OnDeviceError(void* userPtr, RTCError code, const char* message);
  void ClearDeviceError();
  /// Prefix + "`what` failed (" + the callback's messages, else `code`'s name + ")".
  std::string DeviceErrorMessage(const char* what, RTCError code);

  std::string Prefix;
  RTCDevice Device = nullptr;
  RTCScene SceneHandle = nullptr;
  std::mutex ErrorMutex;
  std::string LastError;
};

} // namespace itao

#endif
