// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoBackendFactory.h
 * @brief The visibility backends by name: which one (or two, for the
 *        cross-check) a run uses, and how they are created.
 *
 * Every front-end (the VTK filter, the command line, the benchmark, the
 * Python binding) chooses its backends through this file, so that the names,
 * the values and the messages of an unavailable backend are the same
 * everywhere.
 */
#ifndef itaoBackendFactory_h
#define itaoBackendFactory_h

#include "itaoVisibility.h"

#include <memory>
#include <string>
#include <vector>

namespace itao
{

/// The visibility backend(s) of a run. The values are those of the filter's
/// Backend property and the XML.
enum class BackendKind
{
  OSMesa = 0,     ///< software OpenGL 3.3 (libOSMesa, loaded at run time): the reference
  Embree = 1,     ///< Embree 3 ray casting
  CrossCheck = 2, ///< OSMesa and Embree, compared (CrossCheckStats)
  EGL = 3,        ///< OpenGL 3.3 without a window (libEGL, loaded at run time)
  Auto = 4        ///< EGL on a hardware GPU, else Embree (ResolveBackendKind; the default)
};

/// The default backend kind.
constexpr BackendKind DefaultBackendKind = BackendKind::Auto;

/**
 * The backend kind that runs for `kind`: `kind` itself, except Auto, which
 * is EGL when the EGL backend renders on a hardware GPU (CachedGPUProbe,
 * itaoGPUProbe.h: probed once per process, on the first Auto) and Embree
 * otherwise. Never Auto.
 */
BackendKind ResolveBackendKind(BackendKind kind);

/**
 * `value` (0..4, the values of BackendKind) as a BackendKind. Returns false,
 * leaving `kind` alone, for any other value.
 */
bool BackendKindFromInt(int value, BackendKind& kind);

/**
 * `name` as a BackendKind: "OSMesa", "Embree", "CrossCheck", "EGL" or
 * "Auto", case insensitive. Returns false, leaving `kind` alone, for any other name.
 */
bool BackendKindFromName(const std::string& name, BackendKind& kind);

/// The name of `kind`: "OSMesa", "Embree", "CrossCheck", "EGL" or "Auto" (the
/// first four the VisibilityBackend::GetName() of the single backends).
const char* BackendKindName(BackendKind kind);

/**
 * One backend: OSMesa, Embree (on `numberOfThreads` threads, 0 = every
 * hardware thread), EGL or what Auto resolves to. Returns null with `error` set when it is
 * unavailable or `kind` is CrossCheck (two backends: CreateBackends).
 */
std::unique_ptr<VisibilityBackend> CreateBackend(
  BackendKind kind, int numberOfThreads, std::string& error);

/// The backends of a run.
struct Backends
{
  /// The backend whose results are output (OSMesa for the cross-check).
  std::unique_ptr<VisibilityBackend> Primary;
  /// The cross-check's second backend (Embree); null otherwise.
  std::unique_ptr<VisibilityBackend> Secondary;
};

/**
 * The backends of `kind` (Auto: of ResolveBackendKind(kind)). Returns false when one is unavailable, with one
 * message in `errors` per unavailable backend (OSMesa first), each naming the
 * backend and what to do without it.
 */
bool CreateBackends(
  BackendKind kind, int numberOfThreads, Backends& backends, std::vector<std::string>& errors);

} // namespace itao

#endif
