// itao on data sets that are not polydata (issue 20): .vtu, .vts, .vtr, .vti
// and legacy .vtk of every data set type. The output is the outer surface
// with the arrays, the same as itao on that surface written as .vtp; empty
// and surface-less grids exit non-zero with a one-line reason and no file.
#include "ITAOTestCupGrid.h"
#include "ITAOTestUtilities.h"

#include "vtkDataSetWriter.h"
#include "vtkGeometryFilter.h"
#include "vtkRectilinearGrid.h"
#include "vtkStructuredGrid.h"
#include "vtkXMLDataSetWriter.h"
#include "vtkXMLPolyDataReader.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace
{
const std::string Out = std::string(ITAO_TEST_OUTPUT_DIR) + "/datasets";
const std::string Options = " --subdivision 1 --resolution 64 --backend embree -q";

int Itao(const std::string& args, std::string& err)
{
  return itaotest::RunItao(args, err, Out + "/stderr.txt");
}

using itaotest::ReadVTP;

/// Writes `ds` as VTK XML (the extension follows its type) or legacy .vtk.
void Write(vtkDataSet* ds, const std::string& file)
{
  if (file.size() > 4 && file.substr(file.size() - 4) == ".vtk")
  {
    vtkNew<vtkDataSetWriter> w;
    w->SetInputData(ds);
    w->SetFileName(file.c_str());
    w->SetFileTypeToBinary();
    ASSERT_EQ(w->Write(), 1) << file;
  }
  else
  {
    vtkNew<vtkXMLDataSetWriter> w;
    w->SetInputData(ds);
    w->SetFileName(file.c_str());
    ASSERT_EQ(w->Write(), 1) << file;
  }
}

/// The image `CupBlock()` as a structured grid and as a rectilinear grid.
vtkSmartPointer<vtkStructuredGrid> AsStructured(vtkImageData* image)
{
  auto sg = vtkSmartPointer<vtkStructuredGrid>::New();
  sg->SetDimensions(image->GetDimensions());
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  for (vtkIdType p = 0; p < image->GetNumberOfPoints(); ++p)
  {
    pts->InsertNextPoint(image->GetPoint(p));
  }
  sg->SetPoints(pts);
  sg->GetPointData()->ShallowCopy(image->GetPointData());
  sg->GetCellData()->ShallowCopy(image->GetCellData());
  return sg;
}

vtkSmartPointer<vtkRectilinearGrid> AsRectilinear(vtkImageData* image)
{
  auto rg = vtkSmartPointer<vtkRectilinearGrid>::New();
  const int* dims = image->GetDimensions();
  rg->SetDimensions(dims);
  vtkNew<vtkDoubleArray> coords[3];
  for (int axis = 0; axis < 3; ++axis)
  {
    for (int i = 0; i < dims[axis]; ++i)
    {
      coords[axis]->InsertNextValue(image->GetOrigin()[axis] + i * image->GetSpacing()[axis]);
    }
  }
  rg->SetXCoordinates(coords[0]);
  rg->SetYCoordinates(coords[1]);
  rg->SetZCoordinates(coords[2]);
  rg->GetPointData()->ShallowCopy(image->GetPointData());
  rg->GetCellData()->ShallowCopy(image->GetCellData());
  return rg;
}

/// itao on `input` into `output`; the output read back.
vtkSmartPointer<vtkPolyData> RunOn(const std::string& input, const std::string& output)
{
  std::remove(output.c_str());
  std::string err;
  const int code = Itao(input + " -o " + output + Options, err);
  EXPECT_EQ(code, 0) << input << ": " << err;
  return code == 0 ? ReadVTP(output) : nullptr;
}

/// The cell arrays PMI and InformationAO and the point InformationAO of `a`
/// and `b` are equal value for value.
void ExpectSameAO(vtkPolyData* a, vtkPolyData* b, const std::string& what)
{
  ASSERT_TRUE(a && b) << what;
  ASSERT_EQ(a->GetNumberOfCells(), b->GetNumberOfCells()) << what;
  ASSERT_EQ(a->GetNumberOfPoints(), b->GetNumberOfPoints()) << what;
  for (const char* name : { "PMI", "InformationAO", "VisibleArea" })
  {
    const auto x = itaotest::CellArray(a, name), y = itaotest::CellArray(b, name);
    ASSERT_EQ(x.size(), static_cast<std::size_t>(a->GetNumberOfCells())) << what << " " << name;
    for (std::size_t c = 0; c < x.size(); ++c)
    {
      ASSERT_TRUE(x[c] == y[c] || (std::isnan(x[c]) && std::isnan(y[c])))
        << what << " " << name << " cell " << c << ": " << x[c] << " vs " << y[c];
    }
  }
  const auto x = itaotest::PointArray(a, "InformationAO");
  const auto y = itaotest::PointArray(b, "InformationAO");
  ASSERT_EQ(x, y) << what;
}

class CLIDataSets : public ::testing::Test
{
protected:
  void SetUp() override { ASSERT_EQ(std::system(("mkdir -p " + Out).c_str()), 0); }
};
} // namespace

// An unstructured grid (.vtu and legacy .vtk) gives what its outer surface,
// extracted beforehand and written as .vtp, gives: the cup's boundary faces
// with the grid's own arrays passed through.
TEST_F(CLIDataSets, UnstructuredGridGivesItsSurface)
{
  auto grid = itaotest::CupGrid();
  vtkNew<vtkGeometryFilter> surface;
  surface->SetInputData(grid);
  surface->Update();
  Write(grid, Out + "/cup.vtu");
  Write(grid, Out + "/cup-ug.vtk");
  Write(surface->GetOutput(), Out + "/cup-surface.vtp");

  auto reference = RunOn(Out + "/cup-surface.vtp", Out + "/cup-surface-ao.vtp");
  ASSERT_TRUE(reference);
  EXPECT_EQ(reference->GetNumberOfCells(), itaotest::CupBoundaryFaces());
  for (const char* input : { "/cup.vtu", "/cup-ug.vtk" })
  {
    auto out = RunOn(Out + input, Out + input + ".ao.vtp");
    ExpectSameAO(out, reference, input);
    ASSERT_TRUE(out);
    EXPECT_NE(out->GetCellData()->GetArray("CellTemperature"), nullptr) << input;
    EXPECT_NE(out->GetPointData()->GetArray("PointTemperature"), nullptr) << input;
  }
}

// The same block as image data (.vti, legacy structured points .vtk), a
// structured grid (.vts, legacy .vtk) and a rectilinear grid (.vtr, legacy
// .vtk): each gives the block's box surface, 2 (ab + bc + ca) faces, and all
// give the same AO as the .vti.
TEST_F(CLIDataSets, StructuredInputsGiveTheBoxSurface)
{
  auto image = itaotest::CupBlock();
  Write(image, Out + "/block.vti");
  Write(image, Out + "/block-image.vtk");
  Write(AsStructured(image), Out + "/block.vts");
  Write(AsStructured(image), Out + "/block-sg.vtk");
  Write(AsRectilinear(image), Out + "/block.vtr");
  Write(AsRectilinear(image), Out + "/block-rg.vtk");
  using itaotest::NX;
  using itaotest::NY;
  using itaotest::NZ;

  auto reference = RunOn(Out + "/block.vti", Out + "/block-vti-ao.vtp");
  ASSERT_TRUE(reference);
  EXPECT_EQ(reference->GetNumberOfCells(), 2 * (NX * NY + NY * NZ + NZ * NX));
  for (double p : itaotest::CellArray(reference, "PMI"))
  {
    EXPECT_TRUE(std::isfinite(p)) << "every face of a box is seen";
  }
  for (const char* input :
    { "/block-image.vtk", "/block.vts", "/block-sg.vtk", "/block.vtr", "/block-rg.vtk" })
  {
    auto out = RunOn(Out + input, Out + input + ".ao.vtp");
    ASSERT_TRUE(out) << input;
    EXPECT_EQ(out->GetNumberOfCells(), reference->GetNumberOfCells()) << input;
    // Structured and rectilinear grids number their surface like the image:
    // the same cells, the same AO to rounding (their points are the same values).
    const auto a = itaotest::CellArray(out, "PMI"), b = itaotest::CellArray(reference, "PMI");
    ASSERT_EQ(a.size(), b.size()) << input;
    for (std::size_t c = 0; c < a.size(); ++c)
    {
      EXPECT_NEAR(a[c], b[c], 1e-9 * std::abs(b[c]) + 1e-12) << input << " cell " << c;
    }
  }
}

// An empty grid, a grid of points without cells, a grid of vertices only: a non-zero exit, a one-line
// reason, no output file.
TEST_F(CLIDataSets, EmptyAndSurfacelessGridsFail)
{
  vtkNew<vtkUnstructuredGrid> empty, pointsOnly, vertices;
  vtkNew<vtkPoints> pts;
  for (int k = 0; k < 4; ++k)
  {
    pts->InsertNextPoint(k, k * k, 1 - k);
  }
  pointsOnly->SetPoints(pts);
  vertices->SetPoints(pts);
  for (vtkIdType k = 0; k < 4; ++k)
  {
    vertices->InsertNextCell(VTK_VERTEX, 1, &k);
  }
  Write(empty, Out + "/empty.vtu");
  Write(pointsOnly, Out + "/points.vtu");
  Write(vertices, Out + "/vertices.vtk");
  struct Case
  {
    std::string Input, Expect;
  } cases[] = { { Out + "/empty.vtu", "cannot read" }, // (the reader: "No Points element")
    { Out + "/points.vtu", "holds no cells" }, { Out + "/vertices.vtk", "holds no polygons" } };
  const std::string output = Out + "/bad.vtp";
  for (const Case& c : cases)
  {
    std::remove(output.c_str());
    std::string err;
    EXPECT_NE(Itao(c.Input + " -o " + output + Options, err), 0) << c.Input;
    EXPECT_NE(err.find(c.Expect), std::string::npos) << c.Input << ": " << err;
    EXPECT_EQ(err.find('\n'), err.size() - 1) << "one-line reason expected: " << err;
    EXPECT_FALSE(itaotest::FileExists(output)) << c.Input;
  }
}
