// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoInput.h
 * @brief How `itao` reads its input file: safely, whatever the file holds.
 *
 * - .obj .ply .stl: ITAO's own readers (itaoMeshReader.h), which check every
 *   declared count and index before allocating; the few features they leave
 *   to VTK go the way of the other formats.
 * - .vtp .vtu .vts .vtr .vti .vtk (and those features): VTK's reader runs in
 *   a child process (fork) with a memory limit (setrlimit RLIMIT_AS: the
 *   process's size plus ITAO_MEMORY_LIMIT_MB, default half the physical
 *   memory; not set under AddressSanitizer) and a time limit
 *   (ITAO_READ_TIME_LIMIT seconds, default 300). The child checks the cell
 *   arrays of what it read (offsets, ids, cell types, polyhedron faces) and
 *   writes it as uncompressed XML to a private temporary directory, which the
 *   parent reads back. A crash, an exception, a runaway allocation or a hang
 *   in VTK's reader becomes one line of error.
 * See Documentation/Reliability.md ("Reading input files").
 */
#ifndef itaoInput_h
#define itaoInput_h

#include "vtkDataSet.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

#include <string>

namespace itao
{

/// The extensions `itao` reads, for messages.
extern const char* const InputExtensions;

/**
 * Reads `fileName` by its extension `ext` (lower case, with the dot). On
 * success returns the data set; otherwise null and `error` (one line, without
 * the file name).
 */
vtkSmartPointer<vtkDataSet> ReadInputFile(
  const std::string& fileName, const std::string& ext, std::string& error);

/**
 * For the pictures of itao: `mesh` itself if every polygon and strip has its
 * point ids in range, else a copy (same points and point data) without the
 * cells that do not, nor vertices and lines, with the cell data of the cells
 * kept. The picture code then never reads a point that is not there (the
 * filter skips such cells, but passes them through to its output).
 */
vtkSmartPointer<vtkPolyData> WithValidPolygonsOnly(vtkPolyData* mesh);

} // namespace itao

#endif
