// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoMeshReader.h
 * @brief Readers of ITAO's own for the simple mesh formats (OBJ, PLY ascii and
 *        binary in both byte orders, STL ascii and binary): bounded, checked,
 *        and giving the same mesh as VTK 9.2's readers on the valid files they
 *        take.
 *
 * Why readers of our own: VTK's OBJ, PLY and STL readers trust the counts and
 * indices of the file (a PLY that declares 999,999,999 vertices, a vt index
 * out of range, an STL count of 2^31 crash or run away), and they are also the
 * slowest part of `itao` at scale. These readers check every declared count
 * against the bytes the file holds and against a memory limit before any
 * allocation, check every index, and report the first problem as one line.
 *
 * What they give (the arrays of VTK's readers, so that a mesh read here or by
 * VTK is the same for the filter and for what the filter passes through):
 * - OBJ: points (double, or float when split, as vtkOBJReader), polygons, point "TCoords" and "Normals" where the
 *   faces reference them, cell "GroupIds" (float, 0 before the first `g`).
 *   Where a face's `vt` or `vn` index differs from its `v` index, every face
 *   corner becomes a point of its own, as VTK does. Files with `usemtl`, `l`,
 *   `p` or backslash continuations are NotHandled (VTK's reader, in a child
 *   process, reads them: see itao's input code).
 * - PLY: vertex x y z (float points), nx ny nz ("Normals"), u v / s t /
 *   texture_u texture_v / texture_s texture_t ("TCoords"), red green blue
 *   [alpha] (uchar "RGB"/"RGBA" point scalars); face vertex_indices or
 *   vertex_index, red green blue [alpha] (uchar cell "RGB"/"RGBA"); every other
 *   element and property is read and skipped. Faces with texcoord lists and
 *   tristrips elements are NotHandled.
 * - STL: triangles, points merged where coordinates are equal (in order of
 *   first appearance), triangles that merging makes degenerate dropped, as
 *   VTK's reader does by default. A binary file whose count needs more bytes
 *   than it holds is refused (VTK reads the partial mesh); a count of 0 with
 *   triangles after it reads them all, as VTK does.
 */
#ifndef itaoMeshReader_h
#define itaoMeshReader_h

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace itao
{

/// A polygon mesh and the attributes that the readers carry (empty: absent).
struct MeshData
{
  std::vector<double> Points;              ///< x y z per point
  /// The precision of the points the VTK reader of the format gives: double
  /// for an OBJ whose faces use the vertices as they are (vtkOBJReader), float
  /// for an OBJ split at its texture coordinates or normals, PLY and STL.
  bool DoublePoints = false;
  std::vector<int64_t> Offsets{ 0 };       ///< polygon i is Connectivity[Offsets[i], Offsets[i+1])
  std::vector<int64_t> Connectivity;       ///< point ids, each in [0, points)
  std::vector<float> Normals;              ///< 3 per point ("Normals")
  std::vector<float> TCoords;              ///< 2 per point ("TCoords")
  std::vector<float> GroupIds;             ///< 1 per polygon ("GroupIds", OBJ)
  std::vector<uint8_t> PointColors;        ///< PointColorComponents per point
  int PointColorComponents = 0;            ///< 3 ("RGB") or 4 ("RGBA")
  std::vector<uint8_t> CellColors;         ///< CellColorComponents per polygon
  int CellColorComponents = 0;             ///< 3 ("RGB") or 4 ("RGBA")

  std::size_t NumberOfPoints() const { return this->Points.size() / 3; }
  std::size_t NumberOfPolygons() const { return this->Offsets.size() - 1; }
};

/// What a reader made of a file.
enum class MeshReadStatus
{
  Read,      ///< the mesh is in the MeshData
  Failed,    ///< the file is invalid or needs too much memory: the reason is set
  NotHandled ///< valid as far as read, but uses a feature left to VTK's reader
};

/// The formats of these readers.
enum class MeshFormat
{
  OBJ,
  PLY,
  STL
};

/**
 * The memory limit (bytes) of ITAO's input code: the environment variable
 * ITAO_MEMORY_LIMIT_MB (a positive number of MiB) if set and valid, else half
 * the machine's physical memory (at least 1 GiB).
 */
std::size_t InputMemoryLimit();

/// Reads a mesh of `format` from the bytes of a file (`size` bytes at `data`).
MeshReadStatus ReadMesh(MeshFormat format, const char* data, std::size_t size,
  std::size_t memoryLimit, MeshData& mesh, std::string& why);

/// Reads a mesh file (the whole file is read into memory first, if it fits the limit).
MeshReadStatus ReadMeshFile(MeshFormat format, const std::string& fileName,
  std::size_t memoryLimit, MeshData& mesh, std::string& why);

} // namespace itao

#endif
