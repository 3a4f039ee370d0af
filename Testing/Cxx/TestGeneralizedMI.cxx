// The generalised (Havrda-Charvat/Tsallis) measures of EntropicIndex on a real
// mesh (the cup): the limit q -> 1, the global identity in both directions of
// the channel, the order in q, and the arrays the filter adds.
#include "ITAOTestUtilities.h"

#include "vtkPolyData.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

using itaotest::CellArray;
using itaotest::FieldValue;
using itaotest::PointArray;

namespace
{

struct Outputs
{
  vtkSmartPointer<vtkPolyData> Mesh, Views;
};

Outputs Compute(double q)
{
  static vtkSmartPointer<vtkPolyData> cup = itaotest::ReadOBJ("cup.obj");
  vtkNew<vtkInformationAmbientOcclusion> f;
  f->SetBackendToEmbree();
  f->SetViewpointSubdivision(1);
  f->SetResolution(64);
  f->SetEntropicIndex(q);
  f->SetInputData(cup);
  f->Update();
  Outputs r;
  r.Mesh = vtkSmartPointer<vtkPolyData>::New();
  r.Mesh->DeepCopy(f->GetOutput(0));
  r.Views = vtkSmartPointer<vtkPolyData>::New();
  r.Views->DeepCopy(f->GetOutput(1));
  EXPECT_NE(r.Mesh->GetCellData()->GetArray("PMI"), nullptr) << "the filter computed nothing";
  return r;
}

double MaxAbsDifference(const std::vector<double>& a, const std::vector<double>& b)
{
  double m = 0.0;
  EXPECT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i)
  {
    if (std::isfinite(a[i]) != std::isfinite(b[i]))
    {
      return std::numeric_limits<double>::infinity(); // seen in one, not the other
    }
    if (std::isfinite(a[i]))
    {
      m = std::max(m, std::fabs(a[i] - b[i]));
    }
  }
  return m;
}

} // namespace

// q = 1 +/- 1e-6: GeneralizedPMI and GeneralizedVMI equal the Shannon PMI and
// VMI to 1e-5 relative (1e-5 bits below 1 bit), the global measure to 1e-5
// bits. The difference is the measure's own, first order in q - 1:
// dIq/dq at q = 1 is (ln 2 / 2) sum_v p(v|o) log2^2(p(v|o)/p(v)), so the most
// occluded cup cells (PMI 5.5 bits) differ by 1.05e-5 bits = 1.9e-6 relative
// (measured), the views by 2.8e-6 bits.
TEST(GeneralizedMI, TendsToShannonAsQTendsToOne)
{
  const Outputs shannon = Compute(1.0);
  EXPECT_EQ(shannon.Mesh->GetCellData()->GetArray("GeneralizedPMI"), nullptr);
  EXPECT_EQ(shannon.Views->GetPointData()->GetArray("GeneralizedVMI"), nullptr);
  const auto pmi = CellArray(shannon.Mesh, "PMI");
  const auto vmi = PointArray(shannon.Views, "VMI");
  const double mi = FieldValue(shannon.Mesh, "MutualInformation");
  for (const double q : { 1.0 - 1e-6, 1.0 + 1e-6 })
  {
    const Outputs g = Compute(q);
    const auto gpmi = CellArray(g.Mesh, "GeneralizedPMI");
    const double dPMI = MaxAbsDifference(gpmi, pmi);
    double relative = 0.0;
    for (std::size_t o = 0; o < pmi.size(); ++o)
    {
      if (std::isfinite(pmi[o]))
      {
        relative = std::max(relative, std::fabs(gpmi[o] - pmi[o]) / std::max(1.0, pmi[o]));
      }
    }
    const double dVMI = MaxAbsDifference(PointArray(g.Views, "GeneralizedVMI"), vmi);
    std::cout << "q = 1 " << (q < 1 ? "- " : "+ ") << "1e-6: max |Iq - PMI| " << dPMI
              << " bits (relative " << relative << "), max |Iq(v) - VMI| " << dVMI << " bits\n";
    EXPECT_LT(dPMI, 1e-4); // a finite bound: the same cells are seen
    EXPECT_LT(relative, 1e-5);
    EXPECT_LT(dVMI, 1e-5);
    EXPECT_NEAR(FieldValue(g.Mesh, "GeneralizedMutualInformation"), mi, 1e-5);
    // The Shannon arrays are still the Shannon ones.
    EXPECT_EQ(MaxAbsDifference(CellArray(g.Mesh, "PMI"), pmi), 0.0);
  }
}

// sum_o p(o) Iq(o) = GeneralizedMutualInformation = sum_v p(v) Iq(v): both sums
// equal the joint form (sum_{o,v} p(o,v)^q (p(o) p(v))^(1-q) - 1)/((q-1) ln 2),
// the first accumulated cell by cell in pass 1, the second view by view in
// pass 2. With ProjectedArea importance p(o) = VisibleArea(o) / sum VisibleArea.
TEST(GeneralizedMI, GlobalIdentityFromCellsAndFromViews)
{
  for (const double q : { 0.5, 2.0, 3.0 })
  {
    const Outputs g = Compute(q);
    const auto area = CellArray(g.Mesh, "VisibleArea");
    const auto iq = CellArray(g.Mesh, "GeneralizedPMI");
    const double total = std::accumulate(area.begin(), area.end(), 0.0);
    ASSERT_GT(total, 0.0);
    double fromCells = 0.0;
    for (std::size_t o = 0; o < area.size(); ++o)
    {
      if (area[o] > 0.0)
      {
        ASSERT_TRUE(std::isfinite(iq[o]));
        fromCells += area[o] / total * iq[o];
      }
    }
    const auto pv = PointArray(g.Views, "ViewpointProbability");
    const auto iqv = PointArray(g.Views, "GeneralizedVMI");
    double fromViews = 0.0;
    for (std::size_t v = 0; v < pv.size(); ++v)
    {
      fromViews += pv[v] * iqv[v];
    }
    const double field = FieldValue(g.Mesh, "GeneralizedMutualInformation");
    std::cout << "q = " << q << ": Iq(V,O) field " << field << ", from cells " << fromCells
              << ", from views " << fromViews << " bits\n";
    EXPECT_GT(field, 0.0);
    EXPECT_NEAR(fromCells, field, 1e-9 * field);
    EXPECT_NEAR(fromViews, field, 1e-9 * field);
  }
}

// The Tsallis divergence does not decrease with q ((e^{(q-1)D} - 1)/(q-1) grows
// with q and so does the Renyi divergence D of order q): per cell
// I_0.5 <= PMI <= I_2 (to rounding). InformationAO comes from the generalised
// measure, so it changes with q while staying in [0, 1].
TEST(GeneralizedMI, OrderedInQ)
{
  const Outputs lo = Compute(0.5), one = Compute(1.0), hi = Compute(2.0);
  const auto a = CellArray(lo.Mesh, "GeneralizedPMI");
  const auto p = CellArray(one.Mesh, "PMI");
  const auto b = CellArray(hi.Mesh, "GeneralizedPMI");
  ASSERT_EQ(a.size(), p.size());
  ASSERT_EQ(b.size(), p.size());
  std::size_t finite = 0;
  for (std::size_t o = 0; o < p.size(); ++o)
  {
    if (!std::isfinite(p[o]))
    {
      EXPECT_TRUE(std::isnan(a[o]) && std::isnan(b[o]));
      continue;
    }
    ++finite;
    EXPECT_LE(a[o], p[o] + 1e-9);
    EXPECT_LE(p[o], b[o] + 1e-9);
  }
  EXPECT_GT(finite, 6000u);
  EXPECT_NE(CellArray(lo.Mesh, "InformationAO"), CellArray(hi.Mesh, "InformationAO"));
  for (const Outputs* r : { &lo, &hi })
  {
    for (double ao : CellArray(r->Mesh, "InformationAO"))
    {
      EXPECT_GE(ao, 0.0);
      EXPECT_LE(ao, 1.0);
    }
  }
}
