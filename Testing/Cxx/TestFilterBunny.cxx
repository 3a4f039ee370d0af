// Test 6: the Stanford bunny at the paper's settings (642 viewpoints, 512
// pixels): the two independent visibility backends agree.
#include "ITAOTestUtilities.h"

#include <gtest/gtest.h>

#include <cmath>

TEST(Bunny, CrossCheckAgreement)
{
  auto bunny = itaotest::ReadOBJ("bunny.obj");
  ASSERT_EQ(bunny->GetNumberOfCells(), 69451);
  vtkNew<vtkInformationAmbientOcclusion> f;
  f->SetBackendToCrossCheck();
  ASSERT_EQ(f->GetViewpointSubdivision(), 3);
  ASSERT_EQ(f->GetResolution(), 256);
  f->SetResolution(512); // the paper's setting
  f->SetInputData(bunny);
  f->Update();
  vtkPolyData* out = f->GetOutput(0);
  const double agreement = itaotest::FieldValue(out, "CrossCheckPixelAgreement");
  const double correlation = itaotest::FieldValue(out, "CrossCheckPMICorrelation");
  const double maxDiff = itaotest::FieldValue(out, "CrossCheckMaxPMIDifference");
  std::cout << "bunny cross-check: pixel agreement " << agreement << ", PMI correlation "
            << correlation << ", max |dPMI| " << maxDiff << " bits\n";
  EXPECT_GE(agreement, 0.99);
  EXPECT_GE(correlation, 0.995);
  EXPECT_EQ(f->GetOutput(1)->GetNumberOfPoints(), 642);
  EXPECT_GT(itaotest::FieldValue(out, "MutualInformation"), 0.0);
}
