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
 * Checks the cell arrays of `data` (polydata: verts, lines, polys, strips;
 * unstructured grid: cells, types, polyhedron faces): offsets start at 0,
 * never decrease, end at the connectivity's size; for an unstructured grid
 * also every id in range and every cell's size fits its type. Point ids of
 * polydata may be out of range (the filter skips and counts such cells).
 * False with `error` set on the first problem.
 */
bool CheckCellArrays(vtkDataSet* data, std::string& error);

} // namespace itao

#endif
