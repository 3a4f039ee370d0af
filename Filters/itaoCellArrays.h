// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoCellArrays.h
 * @brief Checks of the cell arrays of a data set before anything reads them:
 *        the filter refuses an input whose offsets are broken (a legacy file
 *        with a negative point count gives such offsets), and itao's reading
 *        child refuses what it would otherwise pass on.
 */
#ifndef itaoCellArrays_h
#define itaoCellArrays_h

#include "ITAOFiltersModule.h"

#include <string>

class vtkDataSet;

namespace itao
{

/**
 * Checks the cell arrays of `data` (polydata: verts, lines, polys, strips;
 * unstructured grid: cells, types, polyhedron faces): offsets start at 0,
 * never decrease, end at the connectivity's size; for an unstructured grid
 * also every id in range and every cell's size fits its type. Point ids of
 * polydata may be out of range (the filter skips and counts such cells).
 * Structured grids: dimensions that match the points; rectilinear grids:
 * coordinate arrays that match the dimensions. Every point and cell data
 * array has one tuple per point or cell. False with `error` set on the
 * first problem.
 */
ITAOFILTERS_EXPORT bool CheckCellArrays(vtkDataSet* data, std::string& error);

} // namespace itao

#endif
