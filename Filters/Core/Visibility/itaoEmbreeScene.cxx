// SPDX-License-Identifier: BSD-3-Clause
#include "itaoEmbreeScene.h"
#include "itaoEmbreeUtilities.h"

#include <cstring>
#include <utility>

namespace itao
{

EmbreeScene::EmbreeScene(std::string prefix)
  : Prefix(std::move(prefix))
{
}

EmbreeScene::~EmbreeScene()
{
  this->ReleaseScene();
  if (this->Device)
  {
    rtcReleaseDevice(this->Device);
  }
}

bool EmbreeScene::CreateDevice(std::string& error)
{
  if (this->Device)
  {
    return true;
  }
  this->Device = rtcNewDevice(nullptr);
  if (!this->Device)
  {
    error = this->Prefix + "rtcNewDevice failed (" + EmbreeErrorName(rtcGetDeviceError(nullptr)) + ")";
    return false;
  }
  rtcSetDeviceErrorFunction(this->Device, &EmbreeScene::OnDeviceError, this);
  return true;
}

bool EmbreeScene::Build(const Scene& scene, RTCFilterFunctionN filter, std::string& error)
{
  this->ReleaseScene();
  if (!ValidateScene(scene, this->Prefix, error))
  {
    return false;
  }
  if (!this->Device)
  {
    error = this->Prefix + "no device";
    return false;
  }
  this->ClearDeviceError();
  this->SceneHandle = rtcNewScene(this->Device);
  if (!this->SceneHandle)
  {
    error = this->DeviceErrorMessage("rtcNewScene", rtcGetDeviceError(this->Device));
    return false;
  }
  // Watertight edges: a ray through a shared edge hits one of its
  // triangles. Without it closed meshes show about one pin hole per 512^2
  // view at 100k triangles; it costs about 10% of the tracing time.
  rtcSetSceneFlags(this->SceneHandle, RTC_SCENE_FLAG_ROBUST);
  if (scene.GetNumberOfTriangles() > 0 && !this->AttachTriangles(scene, filter, error))
  {
    this->ReleaseScene();
    return false;
  }
  rtcCommitScene(this->SceneHandle);
  const RTCError code = rtcGetDeviceError(this->Device);
  if (code != RTC_ERROR_NONE)
  {
    error = this->DeviceErrorMessage("building the scene", code);
    this->ReleaseScene();
    return false;
  }
  return true;
}

bool EmbreeScene::AttachTriangles(const Scene& scene, RTCFilterFunctionN filter, std::string& error)
{
  RTCGeometry geometry = rtcNewGeometry(this->Device, RTC_GEOMETRY_TYPE_TRIANGLE);
  if (!geometry)
  {
    error = this->DeviceErrorMessage("rtcNewGeometry", rtcGetDeviceError(this->Device));
    return false;
  }
  // rtcSetNewGeometryBuffer pads the vertex buffer as Embree requires.
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX,
    0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), scene.GetNumberOfPoints()));
  auto* indices = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX,
    0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), scene.GetNumberOfTriangles()));
  if (!vertices || !indices)
  {
    error = this->DeviceErrorMessage("rtcSetNewGeometryBuffer", rtcGetDeviceError(this->Device));
    rtcReleaseGeometry(geometry);
    return false;
  }
  std::memcpy(vertices, scene.Points.data(), scene.Points.size() * sizeof(float));
  std::memcpy(indices, scene.Triangles.data(), scene.Triangles.size() * sizeof(uint32_t));
  if (filter)
  {
    rtcSetGeometryIntersectFilterFunction(geometry, filter);
  }
  rtcCommitGeometry(geometry);
  // The scene holds its own reference to the geometry.
  rtcAttachGeometry(this->SceneHandle, geometry);
  rtcReleaseGeometry(geometry);
  return true;
}

void EmbreeScene::ReleaseScene()
{
  if (this->SceneHandle)
  {
    rtcReleaseScene(this->SceneHandle);
    this->SceneHandle = nullptr;
  }
}

void EmbreeScene::OnDeviceError(void* userPtr, RTCError code, const char* message)
{
  // Embree may call this from its build threads.
  auto* self = static_cast<EmbreeScene*>(userPtr);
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

void EmbreeScene::ClearDeviceError()
{
  rtcGetDeviceError(this->Device); // resets the device's error code
  std::lock_guard<std::mutex> lock(this->ErrorMutex);
  this->LastError.clear();
}

std::string EmbreeScene::DeviceErrorMessage(const char* what, RTCError code)
{
  std::lock_guard<std::mutex> lock(this->ErrorMutex);
  const std::string detail = !this->LastError.empty() ? this->LastError
    : code != RTC_ERROR_NONE                          ? EmbreeErrorName(code)
                                                      : std::string();
  return this->Prefix + what + " failed" + (detail.empty() ? std::string() : " (" + detail + ")");
}

} // namespace itao
