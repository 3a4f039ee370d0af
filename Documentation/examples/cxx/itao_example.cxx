// SPDX-License-Identifier: BSD-3-Clause
// itao_example: information-theoretic ambient occlusion of an .obj mesh with
// the installed VTK module ITAO::Filters, written as .vtp.
//
//   itao_example INPUT.obj OUTPUT.vtp [SUBDIVISION [RESOLUTION]]
#include "vtkInformationAmbientOcclusion.h"

#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkNew.h"
#include "vtkOBJReader.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkXMLPolyDataWriter.h"

#include <cstdio>
#include <cstdlib>

int main(int argc, char* argv[])
{
  if (argc < 3)
  {
    std::fprintf(stderr, "usage: %s INPUT.obj OUTPUT.vtp [SUBDIVISION [RESOLUTION]]\n", argv[0]);
    return 2;
  }

  vtkNew<vtkOBJReader> reader;
  reader->SetFileName(argv[1]);

  vtkNew<vtkInformationAmbientOcclusion> ao;
  ao->SetInputConnection(reader->GetOutputPort());
  if (argc > 3)
  {
    ao->SetViewpointSubdivision(std::atoi(argv[3])); // default 3: 642 viewpoints
  }
  if (argc > 4)
  {
    ao->SetResolution(std::atoi(argv[4])); // default 256 pixels
  }
  ao->Update();

  vtkPolyData* mesh = ao->GetOutput(0);
  vtkPolyData* viewpoints = ao->GetOutput(1);
  vtkDataArray* mi = mesh->GetFieldData()->GetArray("MutualInformation");
  vtkDataArray* pointAO = mesh->GetPointData()->GetArray("InformationAO");
  if (mesh->GetNumberOfCells() == 0 || !mi || !pointAO)
  {
    std::fprintf(stderr, "%s: no result for %s\n", argv[0], argv[1]);
    return 1;
  }
  double range[2];
  pointAO->GetRange(range);
  std::printf("%lld cells, %lld viewpoints, I(V,O) = %.12g bits, InformationAO in [%g, %g]\n",
    static_cast<long long>(mesh->GetNumberOfCells()),
    static_cast<long long>(viewpoints->GetNumberOfPoints()), mi->GetTuple1(0), range[0], range[1]);

  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetFileName(argv[2]);
  writer->SetInputData(mesh);
  return writer->Write() == 1 ? EXIT_SUCCESS : EXIT_FAILURE;
}
