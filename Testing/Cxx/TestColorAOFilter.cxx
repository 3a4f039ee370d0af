// Colour AO through vtkInformationAmbientOcclusion: the grey case, a uniform
// colour, a red sky over a blue ground on a sphere, the two mappings, bad files,
// and the colours of the viewpoint input's points in place of a texture.
// Every test runs with both visibility backends.
#include "ITAOColorTestImages.h"
#include "ITAOTestUtilities.h"

#include "itaoTypes.h"

#include "vtkCallbackCommand.h"
#include "vtkCellArray.h"
#include "vtkCommand.h"
#include "vtkDoubleArray.h"
#include "vtkIntArray.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkUnsignedCharArray.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace
{
const std::string Out = ITAO_TEST_OUTPUT_DIR;

class ColorAO : public ::testing::TestWithParam<int>
{
protected:
  void SetUp() override { std::system(("mkdir -p " + Out).c_str()); }
  vtkSmartPointer<vtkInformationAmbientOcclusion> Make(const std::string& texture)
  {
    auto f = vtkSmartPointer<vtkInformationAmbientOcclusion>::New();
    f->SetBackend(this->GetParam());
    f->SetViewpointSubdivision(2);
    f->SetResolution(96);
    f->SetColorTextureFileName(texture.c_str());
    return f;
  }
  std::string File(const std::string& name)
  {
    return Out + "/" + vtkInformationAmbientOcclusion::GetBackendName(this->GetParam()) + "-" + name;
  }
  /// A run on an icosphere (level 3) under a red (+Z) / blue (-Z) texture
  /// written as `name`; `sphere` gets the mesh.
  vtkSmartPointer<vtkInformationAmbientOcclusion> RedSky(
    const std::string& name, vtkSmartPointer<vtkPolyData>& sphere)
  {
    const std::string tex = this->File(name);
    EXPECT_TRUE(itaotest::WriteRedBlue(tex, 64, 32));
    sphere = itaotest::Icosphere(3);
    auto f = this->Make(tex);
    f->SetInputData(sphere);
    f->Update();
    return f;
  }
};


/// Component k of every tuple of a cell (or point) array.
std::vector<double> Component(vtkDataArray* a, int k)
{
  std::vector<double> v;
  for (vtkIdType i = 0; a && i < a->GetNumberOfTuples(); ++i)
  {
    v.push_back(a->GetComponent(i, k));
  }
  return v;
}

/// Collects the filter's error (or warning) messages.
struct Errors
{
  std::vector<std::string> Texts;
  vtkNew<vtkCallbackCommand> Command;
  explicit Errors(vtkObject* o, unsigned long event = vtkCommand::ErrorEvent)
  {
    this->Command->SetClientData(this);
    this->Command->SetCallback([](vtkObject*, unsigned long, void* cd, void* data) {
      static_cast<Errors*>(cd)->Texts.push_back(data ? static_cast<const char*>(data) : "");
    });
    o->AddObserver(event, this->Command);
  }
};

/// Every component of every tuple of an array.
std::vector<double> Values(vtkDataArray* a)
{
  std::vector<double> v;
  for (vtkIdType i = 0; a && i < a->GetNumberOfTuples(); ++i)
  {
    for (int k = 0; k < a->GetNumberOfComponents(); ++k)
    {
      v.push_back(a->GetComponent(i, k));
    }
  }
  return v;
}
} // namespace

// The grey case: c = 0 everywhere gives I_a = PMI for every a (the same sums,
// multiplied by 1 - 0), the common scale is InformationAO's, so every channel
// of ColorAOFloat equals InformationAO (cells and points) and ColorAO is its
// 8-bit rounding.
TEST_P(ColorAO, BlackTextureIsTheGreyAO)
{
  const std::string black = this->File("black.png");
  ASSERT_TRUE(itaotest::WriteUniform(black, 64, 32, 0, 0, 0));
  auto cup = itaotest::ReadOBJ("cup.obj");
  auto f = this->Make(black);
  f->SetInputData(cup);
  f->Update();
  vtkPolyData* out = f->GetOutput(0);
  for (vtkDataSetAttributes* att :
    { static_cast<vtkDataSetAttributes*>(out->GetCellData()),
      static_cast<vtkDataSetAttributes*>(out->GetPointData()) })
  {
    vtkDataArray* ao = att->GetArray("InformationAO");
    vtkDataArray* cf = att->GetArray("ColorAOFloat");
    auto* cu = vtkUnsignedCharArray::SafeDownCast(att->GetArray("ColorAO"));
    ASSERT_TRUE(ao && cf && cu);
    ASSERT_EQ(cf->GetNumberOfComponents(), 3);
    ASSERT_EQ(cu->GetNumberOfComponents(), 3);
    ASSERT_EQ(cf->GetNumberOfTuples(), ao->GetNumberOfTuples());
    double maxDiff = 0, lo = 1, hi = 0;
    int maxByte = 0;
    for (vtkIdType i = 0; i < ao->GetNumberOfTuples(); ++i)
    {
      const double g = ao->GetComponent(i, 0);
      lo = std::min(lo, g), hi = std::max(hi, g);
      for (int k = 0; k < 3; ++k)
      {
        maxDiff = std::max(maxDiff, std::fabs(cf->GetComponent(i, k) - g));
        maxByte = std::max(maxByte, std::abs(int(cu->GetValue(3 * i + k)) - int(std::lround(g * 255))));
      }
    }
    std::printf("black texture: InformationAO in [%.3f, %.3f], max |ColorAOFloat - InformationAO| = %.2e\n",
      lo, hi, maxDiff);
    EXPECT_GT(hi - lo, 0.5) << "the cup should have real occlusion";
    EXPECT_LE(maxDiff, 1e-6);
    EXPECT_LE(maxByte, 1);
  }
  // The viewpoint colours are all 0.
  vtkDataArray* c = f->GetOutput(1)->GetPointData()->GetArray("Color");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->GetNumberOfTuples(), 162);
  EXPECT_EQ(c->GetRange(-1)[1], 0.0);
}

// A uniform colour c = (51, 153, 255)/255 = (0.2, 0.6, 1): I_a = (1 - c_a) PMI
// (to the float precision the texture is stored in),
// so ColorPMI_a / (1 - c_a) is PMI in the unsaturated channels R and G, and the
// saturated B channel (I_B = 0) is flat. With NormalizationClip 0 the common
// scale is lo = min(0.8 min PMI, 0.4 min PMI, 0) = 0, hi = 0.8 max PMI, range =
// max(hi, 0.5 bit): nothing is clamped, so 1 - ColorAO_a = (1 - c_a) PMI / range
// and the spreads of R and G are in the ratio 0.8 : 0.4.
TEST_P(ColorAO, UniformColourScalesEachChannel)
{
  const std::string tex = this->File("uniform.png");
  ASSERT_TRUE(itaotest::WriteUniform(tex, 64, 32, 51, 153, 255));
  auto cup = itaotest::ReadOBJ("cup.obj");
  auto f = this->Make(tex);
  f->SetNormalizationClip(0.0);
  f->SetInputData(cup);
  f->Update();
  vtkPolyData* out = f->GetOutput(0);
  const auto pmi = itaotest::CellArray(out, "PMI");
  vtkDataArray* cp = out->GetCellData()->GetArray("ColorPMI");
  vtkDataArray* cf = out->GetCellData()->GetArray("ColorAOFloat");
  ASSERT_TRUE(cp && cf);
  const double scale[3] = { 1 - 0.2, 1 - 0.6, 0.0 };
  double maxRel = 0;
  double lo[3] = { 1, 1, 1 }, hi[3] = { 0, 0, 0 };
  std::size_t seen = 0;
  for (std::size_t o = 0; o < pmi.size(); ++o)
  {
    if (!std::isfinite(pmi[o]))
    {
      continue;
    }
    ++seen;
    for (int k = 0; k < 3; ++k)
    {
      maxRel = std::max(maxRel, std::fabs(cp->GetComponent(o, k) - scale[k] * pmi[o]) / (1 + pmi[o]));
      lo[k] = std::min(lo[k], cf->GetComponent(o, k));
      hi[k] = std::max(hi[k], cf->GetComponent(o, k));
    }
  }
  ASSERT_GT(seen, pmi.size() / 2);
  std::printf("uniform colour: max |ColorPMI_a - (1 - c_a) PMI| / (1 + PMI) = %.2e; spreads R %.4f G %.4f B %.4f\n",
    maxRel, hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  EXPECT_LE(maxRel, 1e-6);
  EXPECT_GT(hi[0] - lo[0], 0.3);
  EXPECT_NEAR((hi[1] - lo[1]) / (hi[0] - lo[0]), 0.4 / 0.8, 1e-5);
  EXPECT_EQ(hi[2], lo[2]) << "the saturated channel must be flat";
  EXPECT_EQ(lo[2], 1.0);
}

// A red sky (+Z half of the viewpoint sphere, c = (1, 0, 0)) over a blue
// ground (-Z half, c = (0, 0, 1)) on a sphere. Derivation, with
// I_a(o) = sum_v I(o,v) (1 - c_a(v)) and I(o,v) = p(v|o) log2(p(o|v)/p(o)):
// - c_G = 0 everywhere, so I_G = sum_v I(o,v) = PMI(o).
// - c_R + c_B = 1 everywhere (also in the bilinear blend at the equator), so
//   (1 - c_R) + (1 - c_B) = 1 and I_R + I_B = PMI: each cell's information is
//   split between the two channels, R getting the blue views' share and B the red views'.
// - A cell facing +Z ("top", z > 0.5) is seen head-on, and so with p(o|v) >
//   p(o), by the red views around +Z, which hold most of its p(v|o); the blue
//   views (below the equator) see it at best obliquely, from just below the
//   equator, or not at all. So I_R(top) (blue views' share) < I_B(top) (red
//   views' share), and after the common decreasing map 1 - (I - lo)/range,
//   ColorAO_R > ColorAO_B: the top comes out red, as if lit by the red sky.
// - By the z -> -z symmetry of the setting, the bottom comes out blue, with
//   the same strength.
TEST_P(ColorAO, RedSkyBlueGround)
{
  vtkSmartPointer<vtkPolyData> sphere;
  auto f = this->RedSky("red-blue.png", sphere);
  vtkPolyData* out = f->GetOutput(0);
  vtkDataArray* cf = out->GetCellData()->GetArray("ColorAOFloat");
  vtkDataArray* cp = out->GetCellData()->GetArray("ColorPMI");
  const auto pmi = itaotest::CellArray(out, "PMI");
  ASSERT_TRUE(cf && cp);
  double top[3] = { 0, 0, 0 }, bottom[3] = { 0, 0, 0 };
  int nTop = 0, nBottom = 0, misordered = 0;
  double maxSplit = 0, maxGrey = 0;
  for (vtkIdType o = 0; o < out->GetNumberOfCells(); ++o)
  {
    double c[3];
    itaotest::CellCentroid(out, o, c);
    const double z = c[2] / std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    if (std::fabs(z) < 0.5)
    {
      continue;
    }
    maxSplit = std::max(maxSplit,
      std::fabs(cp->GetComponent(o, 0) + cp->GetComponent(o, 2) - pmi[o]) / (1 + pmi[o]));
    maxGrey = std::max(maxGrey, std::fabs(cp->GetComponent(o, 1) - pmi[o]) / (1 + pmi[o]));
    const double r = cf->GetComponent(o, 0), g = cf->GetComponent(o, 1), b = cf->GetComponent(o, 2);
    if (z > 0)
    {
      top[0] += r, top[1] += g, top[2] += b, ++nTop;
      misordered += !(cp->GetComponent(o, 0) < cp->GetComponent(o, 2) && r > b);
    }
    else
    {
      bottom[0] += r, bottom[1] += g, bottom[2] += b, ++nBottom;
      misordered += !(cp->GetComponent(o, 2) < cp->GetComponent(o, 0) && b > r);
    }
  }
  ASSERT_GT(nTop, 100);
  ASSERT_GT(nBottom, 100);
  for (int k = 0; k < 3; ++k)
  {
    top[k] /= nTop;
    bottom[k] /= nBottom;
  }
  std::printf("red sky: top mean ColorAO (%.3f, %.3f, %.3f), bottom (%.3f, %.3f, %.3f)\n", top[0],
    top[1], top[2], bottom[0], bottom[1], bottom[2]);
  std::printf("red sky: max |I_R + I_B - PMI| / (1 + PMI) = %.2e, max |I_G - PMI| / (1 + PMI) = %.2e\n",
    maxSplit, maxGrey);
  EXPECT_LE(maxSplit, 1e-9);
  EXPECT_LE(maxGrey, 1e-12);
  EXPECT_EQ(misordered, 0);
  EXPECT_GT(top[0] - top[2], 0.5);
  EXPECT_GT(bottom[2] - bottom[0], 0.5);
  EXPECT_NEAR(top[0], bottom[2], 0.02);
  EXPECT_NEAR(top[2], bottom[0], 0.02);
}

// The viewpoint array Color from an equirectangular map and from a cube cross
// of the same analytic environment agree to 1/255 (16-bit images), with the
// up axis +Y, and equal the environment at the viewpoints to 1/255.
TEST_P(ColorAO, MappingsGiveTheSameViewColours)
{
  const std::string eq = this->File("env-eq.png"), cube = this->File("env-cube.png");
  ASSERT_TRUE(itaotest::Write16(eq, itaotest::EquirectangularImage(2, 256, 128)));
  ASSERT_TRUE(itaotest::Write16(cube, itaotest::CubeCrossImage(2, 64)));
  const double lo[3] = { -1, -1, -1 }, hi[3] = { 1, 1, 1 };
  auto box = itaotest::Box(lo, hi, 2);
  std::vector<std::vector<double>> colours;
  for (int mapping = 0; mapping < 2; ++mapping)
  {
    auto f = this->Make(mapping ? cube : eq);
    f->SetTextureMapping(mapping);
    f->SetTextureUpAxis(vtkInformationAmbientOcclusion::PLUS_Y);
    f->SetResolution(32);
    f->SetInputData(box);
    f->Update();
    vtkPolyData* vp = f->GetOutput(1);
    vtkDataArray* c = vp->GetPointData()->GetArray("Color");
    ASSERT_NE(c, nullptr);
    std::vector<double> v;
    double maxTruth = 0;
    for (vtkIdType i = 0; i < c->GetNumberOfTuples(); ++i)
    {
      // The viewpoint positions are centre + distance * direction; the box is centred at 0.
      double x[3], t[3];
      vp->GetPoint(i, x);
      const double n = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
      for (double& xi : x)
        xi /= n;
      itaotest::Environment(x, t);
      for (int k = 0; k < 3; ++k)
      {
        v.push_back(c->GetComponent(i, k));
        maxTruth = std::max(maxTruth, std::fabs(v.back() - t[k]));
      }
    }
    EXPECT_LE(maxTruth, 1.0 / 255.0) << "mapping " << mapping;
    colours.push_back(v);
  }
  ASSERT_EQ(colours[0].size(), colours[1].size());
  ASSERT_EQ(colours[0].size(), 3u * 162u);
  double maxDiff = 0;
  for (std::size_t i = 0; i < colours[0].size(); ++i)
    maxDiff = std::max(maxDiff, std::fabs(colours[0][i] - colours[1][i]));
  std::printf("viewpoint colours: max |equirect - cube| = %.2e\n", maxDiff);
  EXPECT_LE(maxDiff, 1.0 / 255.0);
}

// Missing, zero-byte, truncated PNG and text-as-PNG: an error that names the
// file; PMI, InformationAO and the viewpoint sphere are still output; no colour arrays.
TEST_P(ColorAO, BadTextureFiles)
{
  const auto bad = itaotest::WriteBadFiles(Out);
  const double lo[3] = { -1, -1, -1 }, hi[3] = { 1, 1, 1 };
  auto box = itaotest::Box(lo, hi, 2);
  for (const std::string& file : bad)
  {
    auto f = this->Make(file);
    f->SetResolution(32);
    Errors errors(f);
    // (The observer takes the message; GlobalWarningDisplayOff would suppress it.)
    f->SetInputData(box);
    f->Update();
    ASSERT_EQ(errors.Texts.size(), 1u) << file;
    EXPECT_NE(errors.Texts[0].find(file), std::string::npos) << errors.Texts[0];
    vtkPolyData* out = f->GetOutput(0);
    EXPECT_NE(out->GetCellData()->GetArray("PMI"), nullptr) << file;
    EXPECT_NE(out->GetCellData()->GetArray("InformationAO"), nullptr) << file;
    EXPECT_NE(out->GetPointData()->GetArray("InformationAO"), nullptr) << file;
    EXPECT_EQ(out->GetCellData()->GetArray("ColorAO"), nullptr) << file;
    EXPECT_EQ(f->GetOutput(1)->GetNumberOfPoints(), 162) << file;
    EXPECT_NE(f->GetOutput(1)->GetPointData()->GetArray("VMI"), nullptr) << file;
    EXPECT_EQ(f->GetOutput(1)->GetPointData()->GetArray("Color"), nullptr) << file;
  }
}

// The viewpoint input's point array Color in place of a texture. The filter's
// own viewpoint output of a texture run holds the c(v) it used at the
// viewpoint positions: fed back through port 1 (absolute positions, each its
// own nearest viewpoint) it gives that run's c(v) and ColorPMI to the bit,
// with a warning when the texture is still set. As unsigned char 0..255,
// black gives the grey case (ColorAOFloat = InformationAO).
TEST_P(ColorAO, ViewpointInputColours)
{
  vtkSmartPointer<vtkPolyData> sphere;
  auto byTexture = this->RedSky("red-blue-input.png", sphere);
  const std::string tex = byTexture->GetColorTextureFileName();
  vtkNew<vtkPolyData> viewpoints;
  viewpoints->DeepCopy(byTexture->GetOutput(1));
  ASSERT_NE(viewpoints->GetPointData()->GetArray("Color"), nullptr);
  const auto reference = Values(byTexture->GetOutput(0)->GetCellData()->GetArray("ColorPMI"));
  ASSERT_FALSE(reference.empty());
  for (const bool withTexture : { false, true })
  {
    auto f = this->Make(withTexture ? tex : "");
    f->SetInputData(sphere);
    f->SetViewpointImportanceData(viewpoints);
    f->CustomViewpointPositionsAbsoluteOn();
    Errors warnings(f, vtkCommand::WarningEvent);
    Errors errors(f);
    f->Update();
    EXPECT_TRUE(errors.Texts.empty());
    ASSERT_EQ(warnings.Texts.size(), withTexture ? 1u : 0u);
    if (withTexture)
    {
      EXPECT_NE(warnings.Texts[0].find("'Color'"), std::string::npos) << warnings.Texts[0];
      EXPECT_NE(warnings.Texts[0].find(tex), std::string::npos) << warnings.Texts[0];
    }
    EXPECT_EQ(Values(f->GetOutput(1)->GetPointData()->GetArray("Color")),
      Values(viewpoints->GetPointData()->GetArray("Color")));
    EXPECT_EQ(Values(f->GetOutput(0)->GetCellData()->GetArray("ColorPMI")), reference);
  }

  // Black as unsigned char on 12 directions (not the viewpoints): the grey case.
  auto cup = itaotest::ReadOBJ("cup.obj");
  vtkNew<vtkPolyData> black;
  vtkNew<vtkPoints> pts;
  vtkNew<vtkUnsignedCharArray> rgba;
  rgba->SetName("Color");
  rgba->SetNumberOfComponents(4);
  for (int i = 0; i < 12; ++i)
  {
    const double z = -1.0 + (i + 0.5) / 6.0, phi = 2.4 * i, r = std::sqrt(1 - z * z);
    pts->InsertNextPoint(3 * r * std::cos(phi), 3 * r * std::sin(phi), 3 * z);
    const unsigned char c[4] = { 0, 0, 0, 255 };
    rgba->InsertNextTypedTuple(c);
  }
  black->SetPoints(pts);
  black->GetPointData()->AddArray(rgba);
  auto f = this->Make("");
  f->SetInputData(cup);
  f->SetViewpointImportanceData(black);
  f->Update();
  vtkDataArray* ao = f->GetOutput(0)->GetCellData()->GetArray("InformationAO");
  vtkDataArray* cf = f->GetOutput(0)->GetCellData()->GetArray("ColorAOFloat");
  ASSERT_TRUE(ao && cf);
  double maxDiff = 0.0;
  for (vtkIdType i = 0; i < ao->GetNumberOfTuples(); ++i)
  {
    for (int k = 0; k < 3; ++k)
    {
      maxDiff = std::max(maxDiff, std::fabs(cf->GetComponent(i, k) - ao->GetComponent(i, 0)));
    }
  }
  EXPECT_LE(maxDiff, 1e-6);
  EXPECT_EQ(f->GetOutput(1)->GetPointData()->GetArray("Color")->GetRange(-1)[1], 0.0);
}

// A bad Color array on the viewpoint input (2 components, an int type, a
// float colour above 1, a point at the centre, fewer tuples than points): one
// error naming the array, no colour arrays, everything else output.
TEST_P(ColorAO, BadViewpointInputColours)
{
  const double lo[3] = { -1, -1, -1 }, hi[3] = { 1, 1, 1 };
  auto box = itaotest::Box(lo, hi, 2);
  for (int bad = 0; bad < 5; ++bad)
  {
    vtkNew<vtkPolyData> points;
    vtkNew<vtkPoints> pts;
    pts->InsertNextPoint(0, 0, bad == 3 ? 0 : 1);
    pts->InsertNextPoint(1, 0, 0);
    vtkSmartPointer<vtkDataArray> color;
    if (bad == 1)
    {
      color = vtkSmartPointer<vtkIntArray>::New();
    }
    else
    {
      color = vtkSmartPointer<vtkDoubleArray>::New();
    }
    color->SetName("Color");
    color->SetNumberOfComponents(bad == 0 ? 2 : 3);
    color->SetNumberOfTuples(bad == 4 ? 1 : 2);
    color->Fill(bad == 2 ? 1.5 : 0.5);
    points->SetPoints(pts);
    points->GetPointData()->AddArray(color);
    auto f = this->Make("");
    f->SetResolution(32);
    f->SetInputData(box);
    f->SetViewpointImportanceData(points);
    Errors errors(f);
    f->Update();
    ASSERT_EQ(errors.Texts.size(), 1u) << bad;
    EXPECT_NE(errors.Texts[0].find("'Color'"), std::string::npos) << errors.Texts[0];
    vtkPolyData* out = f->GetOutput(0);
    EXPECT_NE(out->GetCellData()->GetArray("InformationAO"), nullptr) << bad;
    EXPECT_EQ(out->GetCellData()->GetArray("ColorAO"), nullptr) << bad;
    EXPECT_EQ(f->GetOutput(1)->GetPointData()->GetArray("Color"), nullptr) << bad;
    EXPECT_NE(f->GetOutput(1)->GetPointData()->GetArray("VMI"), nullptr) << bad;
  }
}

INSTANTIATE_TEST_SUITE_P(Backend, ColorAO,
  ::testing::Values(int(vtkInformationAmbientOcclusion::OSMESA),
    int(vtkInformationAmbientOcclusion::EMBREE)),
  itaotest::BackendParamName);
