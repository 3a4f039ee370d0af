// A cup made of voxels, as vtkImageData and as an unstructured grid of
// hexahedra, with point and cell arrays: grid input for the filter and itao
// tests.
#ifndef ITAOTestCupGrid_h
#define ITAOTestCupGrid_h

#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"
#include "vtkThreshold.h"
#include "vtkUnstructuredGrid.h"

namespace itaotest
{

constexpr int NX = 6, NY = 6, NZ = 4; // cells of the block the cup is cut from

/// True for the voxels of a cup: a 6 x 6 x 4 block without its 4 x 4 x 3 top centre.
inline bool InCup(int i, int j, int k)
{
  return !(i >= 1 && i <= 4 && j >= 1 && j <= 4 && k >= 1);
}

/// A 6 x 6 x 4 vtkImageData with a cell array `Inside` (1 in the cup) and
/// `CellTemperature`, and a point array `PointTemperature`.
inline vtkSmartPointer<vtkImageData> CupBlock()
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(NX + 1, NY + 1, NZ + 1);
  image->SetOrigin(-1.5, -1.5, -1.0);
  image->SetSpacing(0.5, 0.5, 0.5);
  vtkNew<vtkDoubleArray> inside, cellT;
  inside->SetName("Inside");
  cellT->SetName("CellTemperature");
  for (int k = 0; k < NZ; ++k)
  {
    for (int j = 0; j < NY; ++j)
    {
      for (int i = 0; i < NX; ++i)
      {
        inside->InsertNextValue(InCup(i, j, k) ? 1.0 : 0.0);
        cellT->InsertNextValue(i + 10.0 * j + 100.0 * k);
      }
    }
  }
  image->GetCellData()->AddArray(inside);
  image->GetCellData()->AddArray(cellT);
  vtkNew<vtkFloatArray> pointT;
  pointT->SetName("PointTemperature");
  for (vtkIdType p = 0; p < image->GetNumberOfPoints(); ++p)
  {
    double x[3];
    image->GetPoint(p, x);
    pointT->InsertNextValue(static_cast<float>(x[0] + 2 * x[1] + 3 * x[2]));
  }
  image->GetPointData()->AddArray(pointT);
  return image;
}

/// The cup as an unstructured grid of hexahedra (voxels).
inline vtkSmartPointer<vtkUnstructuredGrid> CupGrid()
{
  vtkNew<vtkThreshold> threshold;
  threshold->SetInputData(CupBlock());
  threshold->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_CELLS, "Inside");
  threshold->SetLowerThreshold(0.5);
  threshold->SetUpperThreshold(1.5);
  threshold->Update();
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->ShallowCopy(threshold->GetOutput());
  return grid;
}

/// The number of voxel faces of the cup not shared by two of its voxels.
inline int CupBoundaryFaces()
{
  auto in = [](int i, int j, int k) {
    return i >= 0 && j >= 0 && k >= 0 && i < NX && j < NY && k < NZ && InCup(i, j, k);
  };
  int faces = 0;
  for (int k = 0; k < NZ; ++k)
    for (int j = 0; j < NY; ++j)
      for (int i = 0; i < NX; ++i)
      {
        if (!in(i, j, k))
        {
          continue;
        }
        faces += !in(i - 1, j, k) + !in(i + 1, j, k) + !in(i, j - 1, k) + !in(i, j + 1, k) +
          !in(i, j, k - 1) + !in(i, j, k + 1);
      }
  return faces;
}

} // namespace itaotest

#endif
