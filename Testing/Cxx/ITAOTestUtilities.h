// Helpers shared by the filter tests: meshes, reading Data/, running the filter.
#ifndef ITAOTestUtilities_h
#define ITAOTestUtilities_h

#include "vtkInformationAmbientOcclusion.h"

#include "ITAOTestBoxGrid.h"
#include "ITAOTestFiles.h"

#include "itaoTypes.h"

#include "vtkAppendPolyData.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkOBJReader.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkXMLPolyDataReader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <sys/stat.h>
#include <sys/wait.h>
#include <vector>

namespace itaotest
{

inline std::string DataFile(const std::string& name)
{
  return std::string(ITAO_DATA_DIR) + "/" + name;
}

inline vtkSmartPointer<vtkPolyData> ReadOBJ(const std::string& name)
{
  vtkNew<vtkOBJReader> r;
  r->SetFileName(DataFile(name).c_str());
  r->Update();
  vtkSmartPointer<vtkPolyData> pd = r->GetOutput();
  return pd;
}

/// The polydata of a .vtp file (keep the pointer while its arrays are in
/// use: the reader is gone).
inline vtkSmartPointer<vtkPolyData> ReadVTP(const std::string& file)
{
  vtkNew<vtkXMLPolyDataReader> r;
  r->SetFileName(file.c_str());
  r->Update();
  vtkSmartPointer<vtkPolyData> pd = r->GetOutput();
  return pd;
}

/// Data/cup.obj with a point array Temperature = 20 + 10 z.
inline vtkSmartPointer<vtkPolyData> CupWithTemperature()
{
  vtkSmartPointer<vtkPolyData> cup = ReadOBJ("cup.obj");
  vtkNew<vtkDoubleArray> t;
  t->SetName("Temperature");
  for (vtkIdType p = 0; p < cup->GetNumberOfPoints(); ++p)
  {
    t->InsertNextValue(20.0 + 10.0 * cup->GetPoint(p)[2]);
  }
  cup->GetPointData()->AddArray(t);
  return cup;
}

/// An axis-aligned box [lo, hi]^3 made of n x n quads per face, faces outward.
inline void AddBoxQuads(vtkPoints* pts, vtkCellArray* polys, const double lo[3],
  const double hi[3], int n)
{
  BoxFaceGrids(
    lo, hi, n, false, static_cast<std::size_t>(pts->GetNumberOfPoints()),
    [pts](const double* x) { pts->InsertNextPoint(x); },
    [polys](const std::size_t* q) {
      const vtkIdType ids[4] = { vtkIdType(q[0]), vtkIdType(q[1]), vtkIdType(q[2]),
        vtkIdType(q[3]) };
      polys->InsertNextCell(4, ids);
    });
}

inline vtkSmartPointer<vtkPolyData> Box(const double lo[3], const double hi[3], int n)
{
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> polys;
  AddBoxQuads(pts, polys, lo, hi, n);
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->SetPoints(pts);
  pd->SetPolys(polys);
  return pd;
}

inline std::vector<double> CellArray(vtkPolyData* pd, const char* name)
{
  std::vector<double> v;
  vtkDataArray* a = pd->GetCellData()->GetArray(name);
  if (a)
  {
    for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
    {
      v.push_back(a->GetComponent(i, 0));
    }
  }
  return v;
}

inline std::vector<double> PointArray(vtkPolyData* pd, const char* name)
{
  std::vector<double> v;
  vtkDataArray* a = pd->GetPointData()->GetArray(name);
  if (a)
  {
    for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
    {
      v.push_back(a->GetComponent(i, 0));
    }
  }
  return v;
}

inline double FieldValue(vtkPolyData* pd, const char* name)
{
  vtkDataArray* a = vtkDataArray::SafeDownCast(pd->GetFieldData()->GetAbstractArray(name));
  return a ? a->GetComponent(0, 0) : std::nan("");
}

inline void CellCentroid(vtkPolyData* pd, vtkIdType cell, double c[3])
{
  vtkNew<vtkIdList> ids;
  pd->GetCellPoints(cell, ids);
  c[0] = c[1] = c[2] = 0.0;
  for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
  {
    double x[3];
    pd->GetPoint(ids->GetId(k), x);
    for (int j = 0; j < 3; ++j)
    {
      c[j] += x[j] / ids->GetNumberOfIds();
    }
  }
}

#ifdef ITAO_EXECUTABLE
/**
 * Runs the itao program with `args`; returns its exit code and fills `err`
 * with what it printed on stderr (kept in `stderrFile`).
 */
inline int RunItao(const std::string& args, std::string& err, const std::string& stderrFile)
{
  const std::string cmd = std::string(ITAO_EXECUTABLE) + " " + args + " 2>" + stderrFile;
  const int status = std::system(cmd.c_str());
  std::ifstream in(stderrFile);
  err.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
#endif

/// The icosphere of `level` (itao::MakeIcosphere) as triangles of radius `r`.
inline vtkSmartPointer<vtkPolyData> Icosphere(int level, double r = 1.0)
{
  std::vector<double> p;
  std::vector<uint32_t> t;
  itao::MakeIcosphere(level, p, t);
  vtkNew<vtkPoints> pts;
  for (std::size_t i = 0; i < p.size(); i += 3)
  {
    pts->InsertNextPoint(r * p[i], r * p[i + 1], r * p[i + 2]);
  }
  vtkNew<vtkCellArray> polys;
  for (std::size_t i = 0; i < t.size(); i += 3)
  {
    const vtkIdType ids[3] = { t[i], t[i + 1], t[i + 2] };
    polys->InsertNextCell(3, ids);
  }
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->SetPoints(pts);
  pd->SetPolys(polys);
  return pd;
}

/// Means of a cell array over two regions of Data/cup.obj.
struct CupRegions
{
  double InnerBottom = 0.0; ///< cells at z = 0.08 (the inside floor), r < 0.9
  double OuterWall = 0.0;   ///< cells at r > 0.99, 0 < z < 1.2
  int InnerBottomCells = 0;
  int OuterWallCells = 0;
};

inline CupRegions CupRegionMeans(vtkPolyData* cup, const std::vector<double>& values)
{
  CupRegions m;
  for (vtkIdType c = 0; c < cup->GetNumberOfCells(); ++c)
  {
    double x[3];
    CellCentroid(cup, c, x);
    const double r = std::hypot(x[0], x[1]);
    if (std::fabs(x[2] - 0.08) < 1e-6 && r < 0.9)
    {
      m.InnerBottom += values[c];
      ++m.InnerBottomCells;
    }
    else if (r > 0.99 && x[2] > 0.0 && x[2] < 1.2)
    {
      m.OuterWall += values[c];
      ++m.OuterWallCells;
    }
  }
  m.InnerBottom /= std::max(1, m.InnerBottomCells);
  m.OuterWall /= std::max(1, m.OuterWallCells);
  return m;
}

/// A filter on `backend` with the given viewpoint subdivision and resolution.
inline vtkSmartPointer<vtkInformationAmbientOcclusion> MakeFilter(
  int backend, int subdivision, int resolution)
{
  auto f = vtkSmartPointer<vtkInformationAmbientOcclusion>::New();
  f->SetBackend(backend);
  f->SetViewpointSubdivision(subdivision);
  f->SetResolution(resolution);
  return f;
}

/// The name of a test instantiated over backends (gtest's name generator).
inline std::string BackendParamName(const ::testing::TestParamInfo<int>& info)
{
  return vtkInformationAmbientOcclusion::GetBackendName(info.param);
}

inline bool FileExists(const std::string& f)
{
  struct stat st;
  return stat(f.c_str(), &st) == 0;
}

} // namespace itaotest

#endif
