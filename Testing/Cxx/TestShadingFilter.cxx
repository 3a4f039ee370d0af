// Shading by the AO in the filter: ShadedScalar = colourmap(value) x point
// InformationAO for a point and a cell array (area-weighted to the points),
// ShadeRange, ShadedTexture = texel x AO at known texture coordinates, and
// the errors (missing array, missing texture coordinates, unreadable image)
// that leave the other arrays computed.
#include "ITAOTestCupGrid.h"
#include "ITAOTestUtilities.h"

#include "itaoShading.h"

#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkPolygon.h"
#include "vtkUnsignedCharArray.h"

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

namespace
{
const std::string Out = ITAO_TEST_OUTPUT_DIR;

/// Collects the filter's error messages.
struct Errors
{
  std::vector<std::string> Texts;
  vtkNew<vtkCallbackCommand> Command;
  explicit Errors(vtkObject* o)
  {
    this->Command->SetClientData(this);
    this->Command->SetCallback([](vtkObject*, unsigned long, void* cd, void* data) {
      static_cast<Errors*>(cd)->Texts.push_back(data ? static_cast<const char*>(data) : "");
    });
    o->AddObserver(vtkCommand::ErrorEvent, this->Command);
  }
  bool Mention(const std::string& text) const
  {
    for (const std::string& t : this->Texts)
    {
      if (t.find(text) != std::string::npos)
      {
        return true;
      }
    }
    return false;
  }
};

/// The cup with a point array Temperature = 20 + 10 z and a cell array
/// Pressure = the x of the cell's centroid + (cell id mod 7), which varies
/// from cell to cell so that the weighting of the average shows.
vtkSmartPointer<vtkPolyData> Cup()
{
  vtkSmartPointer<vtkPolyData> cup = itaotest::CupWithTemperature();
  vtkNew<vtkFloatArray> pressure;
  pressure->SetName("Pressure");
  for (vtkIdType c = 0; c < cup->GetNumberOfCells(); ++c)
  {
    double x[3];
    itaotest::CellCentroid(cup, c, x);
    pressure->InsertNextValue(static_cast<float>(x[0] + c % 7));
  }
  cup->GetCellData()->AddArray(pressure);
  return cup;
}

vtkSmartPointer<vtkInformationAmbientOcclusion> Filter(vtkPolyData* input)
{
  auto f = itaotest::MakeFilter(vtkInformationAmbientOcclusion::EMBREE, 1, 64);
  f->SetInputData(input);
  return f;
}

/// The area-weighted average at every point of the adjacent cells' values.
std::vector<double> AreaWeighted(vtkPolyData* pd, const std::vector<double>& cell)
{
  std::vector<double> sum(pd->GetNumberOfPoints(), 0.0), weight(pd->GetNumberOfPoints(), 0.0);
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < pd->GetNumberOfCells(); ++c)
  {
    pd->GetCellPoints(c, ids);
    double normal[3];
    const double area =
      vtkPolygon::ComputeArea(pd->GetPoints(), ids->GetNumberOfIds(), ids->GetPointer(0), normal);
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
    {
      sum[ids->GetId(k)] += area * cell[c];
      weight[ids->GetId(k)] += area;
    }
  }
  for (std::size_t p = 0; p < sum.size(); ++p)
  {
    sum[p] /= weight[p];
  }
  return sum;
}

/// round(255 * clamp(c * ao)) for a colour map at t.
int Expected(itao::ColorMap map, double t, double ao, int k)
{
  double rgb[3];
  itao::MapColor(map, t, rgb);
  return static_cast<int>(std::lround(255.0 * std::min(std::max(rgb[k] * ao, 0.0), 1.0)));
}

/// The largest difference between ShadedScalar and expected(point, k), and the
/// share of exactly equal components.
template <class F>
void CompareColors(vtkPolyData* out, const char* name, F expected, int& maxDiff, double& exact)
{
  vtkUnsignedCharArray* rgb =
    vtkUnsignedCharArray::SafeDownCast(out->GetPointData()->GetArray(name));
  ASSERT_NE(rgb, nullptr) << name;
  ASSERT_EQ(rgb->GetNumberOfComponents(), 3);
  ASSERT_EQ(rgb->GetNumberOfTuples(), out->GetNumberOfPoints());
  maxDiff = 0;
  vtkIdType same = 0;
  for (vtkIdType p = 0; p < out->GetNumberOfPoints(); ++p)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int d = std::abs(int(rgb->GetValue(3 * p + k)) - expected(p, k));
      maxDiff = std::max(maxDiff, d);
      same += d == 0;
    }
  }
  exact = double(same) / (3.0 * out->GetNumberOfPoints());
}
}

// A point array through Cool to Warm over its own range [20, 32].
TEST(ShadingFilter, PointArrayIsColourMapTimesAO)
{
  vtkSmartPointer<vtkPolyData> cup = Cup();
  auto f = Filter(cup);
  f->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "Temperature");
  Errors errors(f);
  f->Update();
  ASSERT_TRUE(errors.Texts.empty()) << errors.Texts[0];
  vtkPolyData* out = f->GetOutput();
  const std::vector<double> ao = itaotest::PointArray(out, "InformationAO");
  ASSERT_EQ(ao.size(), static_cast<std::size_t>(cup->GetNumberOfPoints()));
  double lo = 1e300, hi = -1e300;
  for (vtkIdType p = 0; p < cup->GetNumberOfPoints(); ++p)
  {
    lo = std::min(lo, 20.0 + 10.0 * cup->GetPoint(p)[2]);
    hi = std::max(hi, 20.0 + 10.0 * cup->GetPoint(p)[2]);
  }
  EXPECT_NEAR(lo, 20.0, 1e-9);
  EXPECT_NEAR(hi, 32.0, 1e-6);
  int maxDiff = 0;
  double exact = 0;
  CompareColors(out, "ShadedScalar",
    [&](vtkIdType p, int k) {
      const double t = (20.0 + 10.0 * cup->GetPoint(p)[2] - lo) / (hi - lo);
      return Expected(itao::ColorMap::CoolToWarm, t, ao[p], k);
    },
    maxDiff, exact);
  EXPECT_EQ(maxDiff, 0);
  // The AO really shades: the inside floor is darker than the outer wall.
  double spread = *std::max_element(ao.begin(), ao.end()) - *std::min_element(ao.begin(), ao.end());
  EXPECT_GT(spread, 0.3);
  EXPECT_NE(out->GetPointData()->GetArray("InformationAO"), nullptr);
}

// A cell array: the area-weighted average of the adjacent cells, through
// Viridis over the cell values' range.
TEST(ShadingFilter, CellArrayIsAreaWeightedThenShaded)
{
  vtkSmartPointer<vtkPolyData> cup = Cup();
  auto f = Filter(cup);
  f->SetShadeColorMap(vtkInformationAmbientOcclusion::VIRIDIS);
  f->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_CELLS, "Pressure");
  Errors errors(f);
  f->Update();
  ASSERT_TRUE(errors.Texts.empty()) << errors.Texts[0];
  vtkPolyData* out = f->GetOutput();
  const std::vector<double> ao = itaotest::PointArray(out, "InformationAO");
  const std::vector<double> cell = itaotest::CellArray(cup, "Pressure");
  const double lo = *std::min_element(cell.begin(), cell.end());
  const double hi = *std::max_element(cell.begin(), cell.end());
  std::vector<double> sum(cup->GetNumberOfPoints(), 0.0), weight(cup->GetNumberOfPoints(), 0.0);
  std::vector<double> plainSum(cup->GetNumberOfPoints(), 0.0), count(cup->GetNumberOfPoints(), 0.0);
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < cup->GetNumberOfCells(); ++c)
  {
    cup->GetCellPoints(c, ids);
    double normal[3];
    const double area = vtkPolygon::ComputeArea(cup->GetPoints(),
      ids->GetNumberOfIds(), ids->GetPointer(0), normal);
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
    {
      sum[ids->GetId(k)] += area * cell[c];
      weight[ids->GetId(k)] += area;
      plainSum[ids->GetId(k)] += cell[c];
      count[ids->GetId(k)] += 1.0;
    }
  }
  int maxDiff = 0;
  double exact = 0;
  CompareColors(out, "ShadedScalar",
    [&](vtkIdType p, int k) {
      return Expected(itao::ColorMap::Viridis, (sum[p] / weight[p] - lo) / (hi - lo), ao[p], k);
    },
    maxDiff, exact);
  EXPECT_LE(maxDiff, 1); // rounding of the areas, at a rounding boundary
  EXPECT_GT(exact, 0.99);
  // The test tells the weighting apart: an unweighted average would be off.
  int plainDiff = 0;
  double plainExact = 0;
  CompareColors(out, "ShadedScalar",
    [&](vtkIdType p, int k) {
      return Expected(itao::ColorMap::Viridis, (plainSum[p] / count[p] - lo) / (hi - lo), ao[p], k);
    },
    plainDiff, plainExact);
  EXPECT_GT(plainDiff, 10);
  // Not the per-cell values at the points: the plain first-cell value would differ.
  EXPECT_EQ(out->GetCellData()->GetArray("ShadedScalar"), nullptr);
}

// ShadeRange [25, 30] in Grayscale: below 25 black, above 30 the AO itself,
// between, (T - 25) / 5 x AO.
TEST(ShadingFilter, GivenRangeGrayscale)
{
  vtkSmartPointer<vtkPolyData> cup = Cup();
  auto f = Filter(cup);
  f->SetShadeColorMap(vtkInformationAmbientOcclusion::GRAYSCALE);
  f->UseShadeRangeOn();
  f->SetShadeRange(25.0, 30.0);
  f->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "Temperature");
  f->Update();
  vtkPolyData* out = f->GetOutput();
  const std::vector<double> ao = itaotest::PointArray(out, "InformationAO");
  int maxDiff = 0;
  double exact = 0;
  CompareColors(out, "ShadedScalar",
    [&](vtkIdType p, int) {
      const double t =
        std::min(std::max((20.0 + 10.0 * cup->GetPoint(p)[2] - 25.0) / 5.0, 0.0), 1.0);
      return static_cast<int>(std::lround(255.0 * t * ao[p]));
    },
    maxDiff, exact);
  EXPECT_EQ(maxDiff, 0);

  // lo >= hi is refused with an error, and the AO is still there.
  f->SetShadeRange(30.0, 30.0);
  Errors errors(f);
  f->Update();
  EXPECT_TRUE(errors.Mention("ShadeRange")) << (errors.Texts.empty() ? "" : errors.Texts[0]);
  EXPECT_EQ(f->GetOutput()->GetPointData()->GetArray("ShadedScalar"), nullptr);
  EXPECT_NE(f->GetOutput()->GetPointData()->GetArray("InformationAO"), nullptr);
}

// Every point's texture coordinates at the centre of a known texel of a 4 x 4
// PNG: ShadedTexture = texel x AO.
TEST(ShadingFilter, TextureIsTexelTimesAO)
{
  std::system(("mkdir -p " + Out).c_str());
  const std::string png = Out + "/shading-4x4.png";
  cv::Mat image(4, 4, CV_8UC3);
  auto texel = [](int i, int j, int k) { // column i, row j from the top; k = R, G, B
    return k == 0 ? 10 + 60 * i : k == 1 ? 20 + 60 * j : 5 + 25 * (i + j);
  };
  for (int j = 0; j < 4; ++j)
  {
    for (int i = 0; i < 4; ++i)
    {
      image.at<cv::Vec3b>(j, i) = cv::Vec3b(texel(i, j, 2), texel(i, j, 1), texel(i, j, 0));
    }
  }
  ASSERT_TRUE(cv::imwrite(png, image));
  vtkSmartPointer<vtkPolyData> cup = Cup();
  vtkNew<vtkFloatArray> tc;
  tc->SetName("UV");
  tc->SetNumberOfComponents(2);
  for (vtkIdType p = 0; p < cup->GetNumberOfPoints(); ++p)
  {
    const int i = p % 4, j = (p / 4) % 4;
    tc->InsertNextTuple2((i + 0.5) / 4.0, 1.0 - (j + 0.5) / 4.0);
  }
  cup->GetPointData()->SetTCoords(tc);
  auto f = Filter(cup);
  f->SetModelTextureFileName(png.c_str());
  Errors errors(f);
  f->Update();
  ASSERT_TRUE(errors.Texts.empty()) << errors.Texts[0];
  vtkPolyData* out = f->GetOutput();
  const std::vector<double> ao = itaotest::PointArray(out, "InformationAO");
  int maxDiff = 0;
  double exact = 0;
  CompareColors(out, "ShadedTexture",
    [&](vtkIdType p, int k) {
      return static_cast<int>(std::lround(texel(p % 4, (p / 4) % 4, k) * ao[p]));
    },
    maxDiff, exact);
  EXPECT_LE(maxDiff, 1); // the texel went through float / 255
  EXPECT_GT(exact, 0.99);
}

// A missing array, an input without texture coordinates, a missing and a
// corrupt image: each an error that names the problem, and the AO arrays are
// still computed; "None" (ParaView's none choice) is no shading, no error.
TEST(ShadingFilter, ErrorsLeaveTheOtherArrays)
{
  vtkSmartPointer<vtkPolyData> cup = Cup();
  auto check = [&](const std::function<void(vtkInformationAmbientOcclusion*)>& set,
                 const std::string& mention, const char* missing) {
    auto f = Filter(cup);
    set(f);
    Errors errors(f);
    f->Update();
    vtkPolyData* out = f->GetOutput();
    if (mention.empty())
    {
      EXPECT_TRUE(errors.Texts.empty()) << errors.Texts[0];
    }
    else
    {
      EXPECT_TRUE(errors.Mention(mention)) << mention << ": "
                                           << (errors.Texts.empty() ? "no error" : errors.Texts[0]);
    }
    EXPECT_EQ(out->GetPointData()->GetArray(missing), nullptr) << mention;
    EXPECT_NE(out->GetPointData()->GetArray("InformationAO"), nullptr) << mention;
    EXPECT_NE(out->GetCellData()->GetArray("PMI"), nullptr) << mention;
    EXPECT_GT(itaotest::FieldValue(out, "MutualInformation"), 0.5) << mention;
  };
  check([](vtkInformationAmbientOcclusion* f) {
    f->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "Humidity");
  }, "ShadeArray 'Humidity': no point array", "ShadedScalar");
  check([](vtkInformationAmbientOcclusion* f) {
    f->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_CELLS, "Temperature");
  }, "ShadeArray 'Temperature': no cell array", "ShadedScalar");
  check([](vtkInformationAmbientOcclusion* f) {
    f->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "None");
  }, "", "ShadedScalar");

  std::system(("mkdir -p " + Out).c_str());
  const std::string good = Out + "/shading-good.png", bad = Out + "/shading-corrupt.png";
  ASSERT_TRUE(cv::imwrite(good, cv::Mat(2, 2, CV_8UC3, cv::Scalar(255, 255, 255))));
  std::ofstream(bad) << "not an image at all";
  check([&](vtkInformationAmbientOcclusion* f) { f->SetModelTextureFileName(good.c_str()); },
    "no texture coordinates", "ShadedTexture");
  check([](vtkInformationAmbientOcclusion* f) {
    f->SetModelTextureFileName("/nonexistent/spot.png");
  }, "'/nonexistent/spot.png': no such file", "ShadedTexture");
  check([&](vtkInformationAmbientOcclusion* f) { f->SetModelTextureFileName(bad.c_str()); },
    "not a PNG, JPEG, TIFF or BMP", "ShadedTexture");
}

// A vector array gives its magnitude; in a multiblock input the range spans
// every block (the second cup is 100 degrees hotter), so the first block's
// colours use the whole input's range.
TEST(ShadingFilter, MagnitudeAndCompositeRange)
{
  vtkSmartPointer<vtkPolyData> a = Cup(), b = Cup();
  vtkNew<vtkPoints> moved;
  for (vtkIdType p = 0; p < b->GetNumberOfPoints(); ++p)
  {
    const double* x = b->GetPoint(p);
    moved->InsertNextPoint(x[0] + 3.0, x[1], x[2]);
  }
  b->SetPoints(moved);
  for (vtkPolyData* pd : { a.Get(), b.Get() })
  {
    const double offset = pd == b.Get() ? 100.0 : 0.0;
    vtkNew<vtkDoubleArray> v;
    v->SetName("Velocity");
    v->SetNumberOfComponents(3);
    for (vtkIdType p = 0; p < pd->GetNumberOfPoints(); ++p)
    {
      const double t = 20.0 + 10.0 * pd->GetPoint(p)[2] + offset; // |(0.6 t, 0, 0.8 t)| = t
      v->InsertNextTuple3(0.6 * t, 0.0, 0.8 * t);
    }
    pd->GetPointData()->AddArray(v);
  }
  vtkNew<vtkMultiBlockDataSet> mb;
  mb->SetBlock(0, a);
  mb->SetBlock(1, b);
  auto f = itaotest::MakeFilter(vtkInformationAmbientOcclusion::EMBREE, 1, 64);
  f->SetInputData(mb);
  f->SetShadeColorMap(vtkInformationAmbientOcclusion::GRAYSCALE);
  f->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "Velocity");
  Errors errors(f);
  f->Update();
  ASSERT_TRUE(errors.Texts.empty()) << errors.Texts[0];
  auto* out = vtkMultiBlockDataSet::SafeDownCast(f->GetOutputDataObject(0));
  ASSERT_NE(out, nullptr);
  for (unsigned int block = 0; block < 2; ++block)
  {
    vtkPolyData* pd = vtkPolyData::SafeDownCast(out->GetBlock(block));
    ASSERT_NE(pd, nullptr);
    const std::vector<double> ao = itaotest::PointArray(pd, "InformationAO");
    const double offset = block == 1 ? 100.0 : 0.0;
    int maxDiff = 0;
    double exact = 0;
    CompareColors(pd, "ShadedScalar",
      [&](vtkIdType p, int) {
        const double t = (20.0 + 10.0 * pd->GetPoint(p)[2] + offset - 20.0) / 112.0;
        return static_cast<int>(std::lround(255.0 * t * ao[p]));
      },
      maxDiff, exact);
    EXPECT_LE(maxDiff, 1) << "block " << block; // the magnitude's rounding
    EXPECT_GT(exact, 0.99) << "block " << block;
  }
}

// Any data set in: a grid of voxels is replaced by its outer surface, whose
// faces carry the grid's cell array; that array, area-weighted to the
// surface's points, through Viridis times the AO.
TEST(ShadingFilter, GridCellArrayShadesItsSurface)
{
  vtkSmartPointer<vtkUnstructuredGrid> grid = itaotest::CupGrid();
  auto f = itaotest::MakeFilter(vtkInformationAmbientOcclusion::EMBREE, 1, 64);
  f->SetInputData(grid);
  f->SetShadeColorMap(vtkInformationAmbientOcclusion::VIRIDIS);
  f->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_CELLS, "CellTemperature");
  Errors errors(f);
  f->Update();
  ASSERT_TRUE(errors.Texts.empty()) << errors.Texts[0];
  vtkPolyData* out = vtkPolyData::SafeDownCast(f->GetOutputDataObject(0));
  ASSERT_NE(out, nullptr);
  ASSERT_EQ(out->GetNumberOfCells(), itaotest::CupBoundaryFaces());
  const std::vector<double> cell = itaotest::CellArray(out, "CellTemperature");
  ASSERT_EQ(cell.size(), static_cast<std::size_t>(out->GetNumberOfCells()));
  const double lo = *std::min_element(cell.begin(), cell.end());
  const double hi = *std::max_element(cell.begin(), cell.end());
  const std::vector<double> point = AreaWeighted(out, cell);
  const std::vector<double> ao = itaotest::PointArray(out, "InformationAO");
  int maxDiff = 0;
  double exact = 0;
  CompareColors(out, "ShadedScalar",
    [&](vtkIdType p, int k) {
      return Expected(itao::ColorMap::Viridis, (point[p] - lo) / (hi - lo), ao[p], k);
    },
    maxDiff, exact);
  EXPECT_LE(maxDiff, 1);
  EXPECT_GT(exact, 0.99);
}
