// SPDX-License-Identifier: BSD-3-Clause
// itao: information-theoretic ambient occlusion of a mesh, from the command line.
#include "vtkInformationAmbientOcclusion.h"

#include "itaoAtomicFile.h"
#include "itaoCommandLine.h"
#include "itaoInput.h"
#include "itaoMessageTrap.h"
#include "itaoPicture.h"
#include "itaoShading.h"
#include "itaoStrip.h"
#include "itaoTexture.h"
#include "itaoTypes.h"

#include "vtkCallbackCommand.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkDataSet.h"
#include "vtkDataSetAttributes.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkIdList.h"
#include "vtkLogger.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOutputWindow.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkPolyDataWriter.h"
#include "vtkSmartPointer.h"
#include "vtkStringArray.h"
#include "vtkTriangleFilter.h"
#include "vtkXMLPolyDataWriter.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <new>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <utility>
#include <vector>

namespace
{

using itao::cli::Settings;
using itao::cli::ShadingOptions;

std::string Lower(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string Extension(const std::string& name)
{
  const auto dot = name.find_last_of('.');
  return dot == std::string::npos ? std::string() : Lower(name.substr(dot));
}

using itao::MessageTrap;

int Fail(const std::string& message)
{
  std::cerr << "itao: " << message << "\n";
  return 1;
}

/**
 * The faces of the .ply output, all their point ids one after another in
 * `ids` and their sizes in `sizes`: polygons as they are, strips as
 * triangles, vertices and lines dropped. A polygon of more than 255 vertices
 * becomes its triangles (vtkPolygon::Triangulate): the face list's count is
 * a uchar, as VTK's (and ParaView's) PLY reader keeps it in one whatever the
 * header says (an int count of 300 reads back as 44).
 */
void CollectPLYFaces(vtkPolyData* pd, std::vector<vtkIdType>& faceIds, std::vector<vtkIdType>& faceSizes)
{
  vtkNew<vtkIdList> ids;
  vtkNew<vtkIdList> triangles;
  vtkNew<vtkPoints> scratch;
  for (vtkIdType c = 0; c < pd->GetNumberOfCells(); ++c)
  {
    const int type = pd->GetCellType(c);
    pd->GetCellPoints(c, ids);
    const vtkIdType n = ids->GetNumberOfIds();
    if (type == VTK_TRIANGLE_STRIP)
    {
      itao::ForEachStripTriangle(n, ids->GetPointer(0), [&](vtkIdType a, vtkIdType b, vtkIdType c) {
        faceIds.insert(faceIds.end(), { a, b, c });
        faceSizes.push_back(3);
      });
    }
    else if (n > 255 && type == VTK_POLYGON)
    {
      pd->GetCell(c)->Triangulate(0, triangles, scratch);
      for (vtkIdType k = 0; k + 2 < triangles->GetNumberOfIds(); k += 3)
      {
        faceIds.insert(faceIds.end(),
          { triangles->GetId(k), triangles->GetId(k + 1), triangles->GetId(k + 2) });
        faceSizes.push_back(3);
      }
    }
    else if (n >= 3 && (type == VTK_TRIANGLE || type == VTK_QUAD || type == VTK_POLYGON))
    {
      faceIds.insert(faceIds.end(), ids->GetPointer(0), ids->GetPointer(0) + n);
      faceSizes.push_back(n);
    }
  }
}

/**
 * The .ply output in memory (binary little-endian): points with the point
 * InformationAO as grey colour and quality, and the faces of CollectPLYFaces.
 */
std::string EncodePLY(vtkPolyData* pd)
{
  vtkDataArray* ao = pd->GetPointData()->GetArray("InformationAO");
  std::vector<vtkIdType> faceIds; // all faces' ids, one after another
  std::vector<vtkIdType> faceSizes;
  CollectPLYFaces(pd, faceIds, faceSizes);
  const vtkIdType np = pd->GetNumberOfPoints();
  std::ostringstream head;
  head << "ply\nformat binary_little_endian 1.0\ncomment InformationAO by itao: colour = grey AO, "
          "quality = AO in [0,1]\n"
       << "element vertex " << np << "\nproperty float x\nproperty float y\nproperty float z\n"
       << "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty float quality\n"
       << "element face " << faceSizes.size()
       << "\nproperty list uchar int vertex_indices\nend_header\n";
  std::string out = head.str();
  out.reserve(out.size() + 16 * np + 4 * faceIds.size() + faceSizes.size());
  auto put = [&out](const auto& value) {
    out.append(reinterpret_cast<const char*>(&value), sizeof(value));
  };
  for (vtkIdType p = 0; p < np; ++p)
  {
    double x[3];
    pd->GetPoint(p, x);
    for (int k = 0; k < 3; ++k)
    {
      put(static_cast<float>(x[k]));
    }
    const float q = ao ? static_cast<float>(ao->GetComponent(p, 0)) : 0.0f;
    const auto g =
      static_cast<unsigned char>(std::lround(std::min(std::max(q, 0.0f), 1.0f) * 255.0f));
    put(g);
    put(g);
    put(g);
    put(q);
  }
  std::size_t next = 0;
  for (vtkIdType n : faceSizes)
  {
    put(static_cast<unsigned char>(n));
    for (vtkIdType k = 0; k < n; ++k)
    {
      put(static_cast<int32_t>(faceIds[next++]));
    }
  }
  return out;
}

/// The polygons and strips of `mesh` as triangles (vtkTriangleFilter), without its vertices and lines.
vtkSmartPointer<vtkPolyData> Triangulated(vtkPolyData* mesh)
{
  vtkNew<vtkTriangleFilter> tri;
  tri->SetInputData(mesh);
  tri->PassVertsOff();
  tri->PassLinesOff();
  tri->Update();
  return tri->GetOutput();
}

/**
 * For --png-cells and --png-wireframe: every triangle of `mesh` with points of
 * its own, carrying the cell value of `arrayName` (cells) or, for the
 * wireframe, the corner colours (1,0,0), (0,1,0), (0,0,1) in `arrayName`, so
 * that an interpolated colour is a barycentric coordinate.
 */
vtkSmartPointer<vtkPolyData> ExplodeTriangles(vtkPolyData* mesh, const char* arrayName, bool wireframe)
{
  vtkSmartPointer<vtkPolyData> t = Triangulated(mesh);
  vtkDataArray* values = t->GetCellData()->GetArray(arrayName);
  auto out = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> polys;
  vtkNew<vtkFloatArray> colour;
  colour->SetName(arrayName);
  colour->SetNumberOfComponents(3);
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < t->GetNumberOfCells(); ++c)
  {
    t->GetCellPoints(c, ids);
    if (ids->GetNumberOfIds() != 3)
    {
      continue;
    }
    vtkIdType corner[3];
    for (int k = 0; k < 3; ++k)
    {
      corner[k] = pts->InsertNextPoint(t->GetPoint(ids->GetId(k)));
      float rgb[3] = { 0, 0, 0 };
      for (int j = 0; j < 3; ++j)
      {
        rgb[j] = wireframe ? (j == k ? 1.0f : 0.0f)
                           : (values ? static_cast<float>(values->GetComponent(c,
                                         values->GetNumberOfComponents() >= 3 ? j : 0))
                                     : 0.0f);
      }
      colour->InsertNextTuple(rgb);
    }
    polys->InsertNextCell(3, corner);
  }
  out->SetPoints(pts);
  out->SetPolys(polys);
  out->GetPointData()->AddArray(colour);
  return out;
}

/// --png-wireframe: pixels whose barycentric colour has a small component are
/// on an edge (black), the others white; the background stays.
void BarycentricToWireframe(std::vector<uint8_t>& rgb)
{
  for (std::size_t i = 0; i + 2 < rgb.size(); i += 3)
  {
    const int r = rgb[i], g = rgb[i + 1], b = rgb[i + 2];
    const int sum = r + g + b;
    const bool background = std::abs(r - 82) <= 1 && std::abs(g - 87) <= 1 && std::abs(b - 110) <= 1;
    if (background || sum == 0)
    {
      continue;
    }
    const bool edge = std::min(r, std::min(g, b)) * 12 < sum; // a barycentric below 1/12
    rgb[i] = rgb[i + 1] = rgb[i + 2] = edge ? 0 : 255;
  }
}

/// The value of an integer field of `data` (-1 when it has none).
int FieldInt(vtkDataObject* data, const char* name)
{
  vtkDataArray* a = data->GetFieldData()->GetArray(name);
  return a && a->GetNumberOfTuples() > 0 ? static_cast<int>(a->GetComponent(0, 0)) : -1;
}

/**
 * The viewpoints' centre (their mean: an icosphere's directions average to
 * zero) and each viewpoint's offset from it, 3 per viewpoint: the
 * viewpoints sit at centre + distance x radius x direction.
 */
void ViewpointOffsets(vtkPolyData* views, double centre[3], std::vector<double>& offsets)
{
  const vtkIdType nv = views->GetNumberOfPoints();
  offsets.resize(3 * static_cast<std::size_t>(nv));
  centre[0] = centre[1] = centre[2] = 0.0;
  for (vtkIdType v = 0; v < nv; ++v)
  {
    views->GetPoint(v, &offsets[3 * v]);
    for (int k = 0; k < 3; ++k)
    {
      centre[k] += offsets[3 * v + k] / nv;
    }
  }
  for (std::size_t i = 0; i < offsets.size(); ++i)
  {
    offsets[i] -= centre[i % 3];
  }
}

/**
 * The viewpoint of --png: `name` "picture" (the field PictureViewpoint: the
 * lowest-VMI view above the horizon of ViewUp), "best" (BestViewpoint, the
 * lowest VMI), or a 0-based index; a non-zero `direction` overrides it with
 * the viewpoint whose offset (ViewpointOffsets) is nearest to it.
 */
bool PictureView(vtkDataObject* result, const std::vector<double>& offsets, const std::string& name,
  const double direction[3], int& view, std::string& error)
{
  const auto nv = static_cast<long>(offsets.size() / 3);
  char* end = nullptr;
  const long index = std::strtol(name.c_str(), &end, 10);
  if (name == "picture" || name == "best")
  {
    view = FieldInt(result, name == "best" ? "BestViewpoint" : "PictureViewpoint");
  }
  else if (!name.empty() && *end == 0 && index >= 0 && index < nv)
  {
    view = static_cast<int>(index);
  }
  else
  {
    error = "--png-view must be picture, best or a viewpoint 0.." + std::to_string(nv - 1) +
      ", got '" + name + "'";
    return false;
  }
  if (direction[0] != 0 || direction[1] != 0 || direction[2] != 0)
  {
    std::vector<double> directions(offsets);
    for (std::size_t v = 0; v < directions.size(); v += 3)
    {
      const double* x = &offsets[v];
      const double len = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
      for (int k = 0; k < 3; ++k)
        directions[v + k] /= len;
    }
    view = static_cast<int>(itao::NearestDirection(directions, direction));
  }
  return true;
}

/**
 * The triangles of `mesh` over its points moved to `centre` and scaled by
 * 1 / `radius`, with the colours of its point array `arrayName` (RGB, or
 * grey; 8-bit colours scaled to [0, 1]), 3 per point.
 */
void PictureScene(vtkPolyData* mesh, const char* arrayName, const double centre[3], double radius,
  itao::Scene& scene, std::vector<float>& rgb)
{
  vtkSmartPointer<vtkPolyData> t = Triangulated(mesh);
  const vtkIdType np = t->GetNumberOfPoints();
  scene.Points.resize(3 * np);
  rgb.assign(3 * np, 0.0f);
  vtkDataArray* tao = t->GetPointData()->GetArray(arrayName);
  const int comp = tao && tao->GetNumberOfComponents() >= 3 ? 1 : 0; // RGB or grey
  // 8-bit colours (ShadedScalar, ShadedTexture, ColorAO) are 0..255.
  const double scale = tao && tao->GetDataType() == VTK_UNSIGNED_CHAR ? 1.0 / 255.0 : 1.0;
  double x[3];
  for (vtkIdType p = 0; p < np; ++p)
  {
    t->GetPoint(p, x);
    for (int k = 0; k < 3; ++k)
    {
      const double v = (x[k] - centre[k]) / radius;
      scene.Points[3 * p + k] = std::isfinite(v) ? static_cast<float>(v) : 0.0f;
      rgb[3 * p + k] = tao ? static_cast<float>(scale * tao->GetComponent(p, comp * k)) : 0.0f;
    }
  }
  vtkNew<vtkIdList> ids;
  for (vtkIdType cell = 0; cell < t->GetNumberOfCells(); ++cell)
  {
    t->GetCellPoints(cell, ids);
    if (ids->GetNumberOfIds() == 3)
    {
      for (int k = 0; k < 3; ++k)
      {
        scene.Triangles.push_back(static_cast<uint32_t>(ids->GetId(k)));
      }
    }
  }
}

/// How --png looks: the point array shown, cel shading, edges, size and up.
struct PictureStyle
{
  const char* ArrayName = "InformationAO";
  int ToonBands = 0; ///< > 0: cel shaded
  bool Wireframe = false; ///< the mesh of ExplodeTriangles drawn as its edges
  int Size = 800;
  const double* Up = nullptr;
};

/**
 * Renders `mesh` shaded by a point array from the viewpoint at `offset` from
 * the viewpoints' `centre` (ViewpointOffsets), encoded in `bytes` in the
 * format of the extension of `fileName`.
 */
bool RenderPicture(vtkPolyData* mesh, const double centre[3], const double offset[3],
  double distance, const PictureStyle& style, const std::string& fileName,
  std::vector<uint8_t>& bytes, std::string& error)
{
  const double radius =
    std::sqrt(offset[0] * offset[0] + offset[1] * offset[1] + offset[2] * offset[2]) / distance;
  itao::Scene scene;
  std::vector<float> rgb;
  PictureScene(mesh, style.ArrayName, centre, radius, scene, rgb);
  const itao::Camera cam =
    itao::MakeCamera(offset, distance, itao::Projection::Perspective, style.Size, style.Up);
  std::vector<uint8_t> pixels;
  const bool rendered = style.ToonBands > 0
    ? itao::RenderToonPicture(scene, rgb, cam, style.ToonBands, pixels, error)
    : itao::RenderColoredPicture(scene, rgb, cam, pixels, error);
  if (rendered && style.Wireframe)
  {
    BarycentricToWireframe(pixels);
  }
  return rendered &&
    itao::EncodePicture(Extension(fileName), pixels, style.Size, style.Size, bytes, error);
}

/**
 * Checks the shading options against the mesh that was read (the array
 * exists, as a point or else a cell array; the texture reads; the mesh has
 * texture coordinates) and sets them on the filter. Returns false with
 * `error` set.
 */
bool ApplyShadingOptions(const ShadingOptions& o, vtkDataSet* mesh,
  vtkInformationAmbientOcclusion* filter, std::string& error)
{
  if ((o.ColorMap >= 0 || o.HaveRange) && o.Array.empty())
  {
    error = "--colormap and --shade-range need --shade ARRAY";
    return false;
  }
  if (!o.Array.empty())
  {
    const bool points = mesh->GetPointData()->GetAbstractArray(o.Array.c_str()) != nullptr;
    if (!points && !mesh->GetCellData()->GetAbstractArray(o.Array.c_str()))
    {
      std::string names;
      for (vtkDataSetAttributes* d :
        { static_cast<vtkDataSetAttributes*>(mesh->GetPointData()),
          static_cast<vtkDataSetAttributes*>(mesh->GetCellData()) })
      {
        for (int k = 0; k < d->GetNumberOfArrays(); ++k)
        {
          const char* n = d->GetArrayName(k);
          names += std::string(names.empty() ? "" : ", ") + (n ? n : "(unnamed)");
        }
      }
      error = "--shade: no point or cell array '" + o.Array + "' in the input (" +
        (names.empty() ? std::string("it has none") : "it has " + names) + ")";
      return false;
    }
    filter->SetInputArrayToProcess(0, 0, 0,
      points ? vtkDataObject::FIELD_ASSOCIATION_POINTS : vtkDataObject::FIELD_ASSOCIATION_CELLS,
      o.Array.c_str());
    if (o.ColorMap >= 0)
    {
      filter->SetShadeColorMap(o.ColorMap);
    }
    if (o.HaveRange)
    {
      filter->UseShadeRangeOn();
      filter->SetShadeRange(o.Range[0], o.Range[1]);
    }
  }
  if (!o.ModelTexture.empty())
  {
    int width, height;
    std::vector<float> image;
    if (!itao::ReadImage(o.ModelTexture, width, height, image, error))
    {
      error = "--model-texture: " + error;
      return false;
    }
    vtkDataArray* tc = mesh->GetPointData()->GetTCoords();
    if (!tc || tc->GetNumberOfComponents() < 2)
    {
      error = "--model-texture: the input has no texture coordinates (u, v per point)";
      return false;
    }
    filter->SetModelTextureFileName(o.ModelTexture.c_str());
  }
  return true;
}

/// Why `data` (what the reader gave) has nothing to occlude, or "": polydata
/// needs polygons; another data set needs cells (its outer surface is
/// extracted by the filter, and checked after it).
std::string NoSurfaceReason(vtkDataSet* data)
{
  if (!data)
  {
    return " holds no data set (not a mesh file)";
  }
  if (auto* pd = vtkPolyData::SafeDownCast(data))
  {
    return pd->GetNumberOfPolys() + pd->GetNumberOfStrips() == 0
      ? " holds no polygons (an empty mesh, or not a mesh file)"
      : "";
  }
  return data->GetNumberOfCells() == 0
    ? std::string(" holds no cells (an empty ") + data->GetClassName() + ")"
    : "";
}

/**
 * VTK's messages reach the user through the MessageTraps (ErrorEvent) as one
 * line, never as VTK's multi-line dumps. (Turning GlobalWarningDisplay off
 * instead would also stop vtkErrorMacro from raising ErrorEvent.)
 */
class SilentOutputWindow : public vtkOutputWindow
{
public:
  static SilentOutputWindow* New();
  vtkTypeMacro(SilentOutputWindow, vtkOutputWindow);
  void DisplayText(const char*) override {}

protected:
  SilentOutputWindow() = default;
};
vtkStandardNewMacro(SilentOutputWindow);

/// One output of the run: the option that named it and its path.
struct OutputFile
{
  std::string Option;
  std::string Path;
};

/**
 * Before any work: an output equal to an input or to another output is a
 * usage error (exit status 2); an output that cannot be written (missing or
 * read-only directory, a directory, a read-only file) is an error (1).
 * Returns 0 when all can be written.
 */
int CheckOutputs(const std::vector<OutputFile>& outputs, const std::vector<OutputFile>& inputs)
{
  for (std::size_t i = 0; i < outputs.size(); ++i)
  {
    for (const OutputFile& in : inputs)
    {
      if (itao::SameFile(outputs[i].Path, in.Path))
      {
        std::cerr << "itao: " << outputs[i].Option << " " << outputs[i].Path << " is the "
                  << in.Option << " file: it would be overwritten\n";
        return 2;
      }
    }
    for (std::size_t j = 0; j < i; ++j)
    {
      if (itao::SameFile(outputs[i].Path, outputs[j].Path))
      {
        std::cerr << "itao: " << outputs[i].Option << " and " << outputs[j].Option
                  << " name the same file " << outputs[i].Path << "\n";
        return 2;
      }
    }
  }
  for (const OutputFile& out : outputs)
  {
    std::string error;
    if (!itao::CheckOutputPath(out.Path, error))
    {
      return Fail(error);
    }
  }
  return 0;
}

/// Runs the VTK writer `w` into memory and puts what it wrote in `bytes`
/// (`output` is its accessor of the string); on failure says which (`kind`) writer failed.
template <typename Writer, typename Output>
bool WriteToString(Writer* w, Output output, const char* kind, std::string& bytes, std::string& error)
{
  w->WriteToOutputStringOn();
  if (!w->Write() || w->GetErrorCode() != 0)
  {
    error = std::string("the VTK ") + kind + " writer failed";
    return false;
  }
  bytes = (w->*output)();
  return true;
}

/// The .vtp (XML, all arrays in raw appended data, compressed as `compression` says) or .vtk
/// (legacy binary) output in memory.
bool EncodeVTK(vtkPolyData* pd, bool xml, itao::cli::Compression compression, std::string& bytes,
  std::string& error)
{
  if (xml)
  {
    vtkNew<vtkXMLPolyDataWriter> w;
    w->SetInputData(pd);
    // Raw appended data rather than base64: a quarter smaller, and its
    // encoding took most of the writing time at millions of cells. VTK's and
    // ParaView's readers read both.
    w->SetDataModeToAppended();
    w->EncodeAppendedDataOff();
    switch (compression)
    {
      case itao::cli::Compression::None:
        w->SetCompressorTypeToNone();
        break;
      case itao::cli::Compression::LZ4:
        w->SetCompressorTypeToLZ4();
        break;
      case itao::cli::Compression::ZLib:
        w->SetCompressorTypeToZLib();
        break;
    }
    return WriteToString(w.GetPointer(), &vtkXMLPolyDataWriter::GetOutputString, "XML", bytes, error);
  }
  vtkNew<vtkPolyDataWriter> w;
  w->SetInputData(pd);
  w->SetFileTypeToBinary();
  return WriteToString(w.GetPointer(), &vtkPolyDataWriter::GetOutputStdString, "legacy", bytes, error);
}

/**
 * Writes every output or none: each goes to its temporary file (AtomicFile),
 * all are finished (flushed, synced, closed, each step checked), and only then
 * renamed into place, one after the other. A failure before the renames
 * leaves every target as it was.
 */
bool WriteOutputs(const std::vector<std::pair<std::string, std::string>>& outputs, std::string& error)
{
  std::vector<itao::AtomicFile> files(outputs.size());
  for (std::size_t i = 0; i < outputs.size(); ++i)
  {
    if (!files[i].Open(outputs[i].first, error) || !files[i].Write(outputs[i].second, error) ||
      !files[i].Finish(error))
    {
      return false;
    }
  }
  for (itao::AtomicFile& f : files)
  {
    if (!f.Publish(error))
    {
      return false;
    }
  }
  return true;
}

/// Whether no viewpoint saw any cell of `result` (nothing was computed).
bool NothingComputed(vtkPolyData* result, vtkPolyData* viewpoints)
{
  vtkDataArray* area = result->GetCellData()->GetArray("VisibleArea");
  if (!area || !viewpoints || viewpoints->GetNumberOfPoints() == 0)
  {
    return true;
  }
  for (vtkIdType c = 0; c < area->GetNumberOfTuples(); ++c)
  {
    if (area->GetComponent(c, 0) > 0)
    {
      return false;
    }
  }
  return true;
}

/**
 * --weights gives viewpoint importance: without --importance it implies
 * --importance custom (the file is evidently meant to be used); with another
 * --importance, a file of weights only (1 or 4 numbers a line) is refused, as
 * its weights would be ignored, and a file with colours (7 numbers a line)
 * gives only its colours. Returns 0, or the exit status 2 with the message.
 */
int ResolveWeightsImportance(vtkInformationAmbientOcclusion* filter, const std::string& weightsFile,
  bool importanceGiven, vtkPolyData* customPoints)
{
  if (weightsFile.empty() ||
    (importanceGiven && filter->GetImportanceMode() == vtkInformationAmbientOcclusion::CUSTOM))
  {
    return 0;
  }
  if (!importanceGiven)
  {
    filter->SetImportanceMode(vtkInformationAmbientOcclusion::CUSTOM);
    return 0;
  }
  if (customPoints && customPoints->GetPointData()->GetArray("Color"))
  {
    return 0;
  }
  std::cerr << "itao: --weights " << weightsFile << " gives viewpoint importance, which only "
            << "--importance custom uses (leave --importance out, or make it custom)\n";
  return 2;
}

/// VTK's messages reach the user only through the MessageTraps.
void SilenceVTK()
{
  vtkNew<SilentOutputWindow> silent;
  vtkOutputWindow::SetInstance(silent);
  vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
}

/**
 * Before any work: the outputs' formats, --weights against --importance,
 * outputs that would overwrite an input or each other or cannot be written.
 * Returns 0, or the exit status after the message.
 */
int CheckFiles(const Settings& s, vtkInformationAmbientOcclusion* filter)
{
  const std::string outExt = Extension(s.Output);
  if (outExt != ".vtp" && outExt != ".vtk" && outExt != ".ply")
  {
    return Fail("output must be .vtp, .vtk or .ply: " + s.Output);
  }
  const std::string picExt = Extension(s.Picture);
  if (!s.Picture.empty() && picExt != ".png" && picExt != ".jpg" && picExt != ".jpeg")
  {
    return Fail("picture must be .png or .jpg: " + s.Picture);
  }
  if (int status = ResolveWeightsImportance(filter, s.WeightsFile, s.ImportanceGiven, s.CustomPoints))
  {
    return status;
  }
  std::vector<OutputFile> outputs = { { "-o", s.Output } };
  if (!s.ViewpointsFile.empty())
    outputs.push_back({ "--viewpoints", s.ViewpointsFile });
  if (!s.Picture.empty())
    outputs.push_back({ "--png", s.Picture });
  std::vector<OutputFile> inputs = { { "input", s.Input } };
  if (!s.WeightsFile.empty())
    inputs.push_back({ "--weights", s.WeightsFile });
  if (!s.Texture.empty())
    inputs.push_back({ "--texture", s.Texture });
  if (!s.Shading.ModelTexture.empty())
    inputs.push_back({ "--model-texture", s.Shading.ModelTexture });
  return CheckOutputs(outputs, inputs);
}

/// --texture: the user asked for colour, so a bad texture is an error before any work.
int ApplyTexture(const Settings& s, vtkInformationAmbientOcclusion* filter)
{
  if (s.Texture.empty())
  {
    return 0;
  }
  itao::EnvironmentTexture check;
  std::string why = itao::InputFileProblem(s.Texture);
  if (!why.empty())
  {
    return Fail("cannot read the texture " + s.Texture + ": " + why);
  }
  if (!check.Load(s.Texture, static_cast<itao::TextureMapping>(s.TextureMapping), s.TextureUp, why))
  {
    return Fail(why);
  }
  filter->SetColorTextureFileName(s.Texture.c_str());
  filter->SetTextureMapping(s.TextureMapping);
  filter->SetTextureUpAxis(s.TextureUp);
  return 0;
}

/**
 * Reads the input (itaoInput.h: ITAO's own readers, or VTK's in a child
 * process) into `mesh` and checks that it has a surface and the arrays the
 * shading options name. Returns 0, or 1 after the message.
 */
int ReadMesh(const Settings& s, vtkInformationAmbientOcclusion* filter,
  vtkSmartPointer<vtkDataSet>& mesh)
{
  if (const std::string why = itao::InputFileProblem(s.Input); !why.empty())
  {
    return Fail("cannot read " + s.Input + ": " + why);
  }
  struct stat st;
  if (stat(s.Input.c_str(), &st) != 0 || st.st_size == 0)
  {
    return Fail(s.Input + " is empty");
  }
  std::string error;
  mesh = itao::ReadInputFile(s.Input, Extension(s.Input), error);
  if (!mesh)
  {
    return Fail(error.rfind("unknown input format", 0) == 0 ? error
                                                            : "cannot read " + s.Input + ": " + error);
  }
  if (std::string why = NoSurfaceReason(mesh); !why.empty())
  {
    return Fail(s.Input + why);
  }
  return ApplyShadingOptions(s.Shading, mesh, filter, error) ? 0 : Fail(error);
}

/// Runs the filter on `mesh` (a progress bar on a terminal); its wall time in `seconds`.
void RunFilter(const Settings& s, vtkInformationAmbientOcclusion* filter, vtkDataSet* mesh,
  MessageTrap& trap, double& seconds)
{
  trap.Watch(filter);
  trap.WatchWarnings(filter);
  vtkNew<vtkCallbackCommand> bar;
  const bool tty = !s.Quiet && isatty(STDERR_FILENO);
  bar->SetCallback([](vtkObject*, unsigned long, void*, void* data) {
    const double p = *static_cast<double*>(data);
    const int width = 40, filled = static_cast<int>(p * width + 0.5);
    std::fprintf(stderr, "\r[%.*s%*s] %3d%%", filled, "########################################",
      width - filled, "", static_cast<int>(p * 100 + 0.5));
    std::fflush(stderr);
  });
  const unsigned long observer = tty ? filter->AddObserver(vtkCommand::ProgressEvent, bar) : 0;
  filter->SetInputData(mesh);
  if (s.CustomPoints)
  {
    filter->SetViewpointImportanceData(s.CustomPoints);
  }
  const auto t0 = std::chrono::steady_clock::now();
  filter->Update();
  seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (tty)
  {
    filter->RemoveObserver(observer);
    std::fprintf(stderr, "\r%*s\r", 48, "");
  }
}

/**
 * Whether the filter computed something: no error, polygons on the outer
 * surface of a data set, a viewpoint that sees the mesh. Returns 0 (and
 * prints the warnings unless quiet), or 1 after the message.
 */
int CheckResult(const Settings& s, vtkInformationAmbientOcclusion* filter, vtkDataSet* mesh,
  const MessageTrap& trap)
{
  vtkPolyData* result = filter->GetOutput(0);
  if (trap.GetFirstError().empty() && !vtkPolyData::SafeDownCast(mesh) &&
    result->GetNumberOfPolys() + result->GetNumberOfStrips() == 0)
  {
    return Fail("the outer surface of " + s.Input + " holds no polygons (a " +
      mesh->GetClassName() + " of " + std::to_string(mesh->GetNumberOfCells()) +
      " cells without faces)");
  }
  if (!trap.GetFirstError().empty() || !result->GetCellData()->GetArray("PMI") ||
    !result->GetFieldData()->GetArray("MutualInformation"))
  {
    std::string why = trap.GetFirstError().empty() ? "the filter produced no result" : trap.GetFirstError();
    if (why.find("OSMesa") != std::string::npos)
    {
      why += "\n  install it with: apt-get install libosmesa6   (or use --backend embree)";
    }
    if (why.find("EGL backend") != std::string::npos)
    {
      why += "\n  install it with: apt-get install libegl1 libegl-mesa0   (or use --backend osmesa)";
    }
    return Fail(why);
  }
  if (NothingComputed(result, filter->GetOutput(1)))
  {
    std::string why;
    for (const std::string& w : trap.GetWarnings())
    {
      why += (why.empty() ? "" : " ") + w;
    }
    return Fail("nothing computed for " + s.Input + ": " +
      (why.empty() ? std::string("no viewpoint sees the mesh") : why));
  }
  for (const std::string& w : trap.GetWarnings())
  {
    if (!s.Quiet)
      std::cerr << "itao: warning: " << w << "\n";
  }
  return 0;
}

/// One output file: its path and its bytes.
using Encoded = std::pair<std::string, std::string>;

/**
 * --png in memory: the mesh (its valid polygons; with --png-cells or
 * --png-wireframe as separate triangles) shaded by --png-array, else the
 * shaded array, the colour AO or the point InformationAO, from `view`.
 */
bool EncodePicture(const Settings& s, vtkInformationAmbientOcclusion* filter, int view,
  const double centre[3], const std::vector<double>& offsets, Encoded& file, std::string& error)
{
  vtkPolyData* result = filter->GetOutput(0);
  vtkPointData* arrays = result->GetPointData();
  const std::string shade = !s.PictureArray.empty() ? s.PictureArray
    : arrays->GetArray("ShadedScalar")              ? "ShadedScalar"
    : arrays->GetArray("ShadedTexture")             ? "ShadedTexture"
    : arrays->GetArray("ColorAOFloat")              ? "ColorAOFloat"
                                                    : "InformationAO";
  // The filter skips cells with point ids out of range but passes them on.
  vtkSmartPointer<vtkPolyData> pictured = itao::WithValidPolygonsOnly(result);
  if (s.PictureCells || s.PictureWireframe)
  {
    if (s.PictureCells && !result->GetCellData()->GetArray(shade.c_str()))
    {
      error = "--png-cells: no cell array '" + shade + "'";
      return false;
    }
    pictured = ExplodeTriangles(pictured, shade.c_str(), s.PictureWireframe);
  }
  else if (!arrays->GetArray(shade.c_str()))
  {
    error = "--png-array: no point array '" + shade + "'";
    return false;
  }
  PictureStyle style;
  style.ArrayName = shade.c_str();
  style.ToonBands = s.ToonBands;
  style.Wireframe = s.PictureWireframe;
  style.Size = s.PictureSize;
  style.Up = filter->GetViewUp();
  std::vector<uint8_t> bytes;
  if (!pictured->GetPointData()->GetArray(style.ArrayName) || view < 0 ||
    static_cast<std::size_t>(view) >= offsets.size() / 3)
  {
    error = "picture " + s.Picture + ": no result to picture";
    return false;
  }
  if (!RenderPicture(pictured, centre, &offsets[3 * view], filter->GetDistanceFactor(), style,
        s.Picture, bytes, error))
  {
    error = "picture " + s.Picture + ": " + error;
    return false;
  }
  file = { s.Picture, std::string(bytes.begin(), bytes.end()) };
  return true;
}

/**
 * Every output in memory (written later, all or none, by WriteOutputs):
 * the mesh, the viewpoint sphere, the picture. `pictureView` is the
 * picture's viewpoint. Returns 0, or 1 after the message.
 */
int EncodeOutputs(const Settings& s, vtkInformationAmbientOcclusion* filter,
  std::vector<Encoded>& files, int& pictureView)
{
  vtkPolyData* result = filter->GetOutput(0);
  vtkPolyData* views = filter->GetOutput(1);
  double centre[3];
  std::vector<double> offsets;
  ViewpointOffsets(views, centre, offsets);
  std::string error;
  if (!PictureView(result, offsets, s.PictureView, s.PictureDirection, pictureView, error))
  {
    return Fail(error);
  }
  const std::string outExt = Extension(s.Output);
  files.emplace_back(s.Output, std::string());
  if (outExt == ".ply")
  {
    files.back().second = EncodePLY(result);
  }
  else if (!EncodeVTK(result, outExt == ".vtp", s.VTPCompression, files.back().second, error))
  {
    return Fail("cannot write " + s.Output + ": " + error);
  }
  if (!s.ViewpointsFile.empty())
  {
    files.emplace_back(s.ViewpointsFile, std::string());
    if (!EncodeVTK(views, true, s.VTPCompression, files.back().second, error))
    {
      return Fail("cannot write " + s.ViewpointsFile + ": " + error);
    }
  }
  if (!s.Picture.empty())
  {
    files.emplace_back();
    if (!EncodePicture(s, filter, pictureView, centre, offsets, files.back(), error))
    {
      return Fail(error);
    }
  }
  return 0;
}

/// The summary line (and the picture's viewpoint) on stdout.
void PrintSummary(const Settings& s, vtkInformationAmbientOcclusion* filter, double seconds,
  int pictureView)
{
  vtkPolyData* result = filter->GetOutput(0);
  const double mi = result->GetFieldData()->GetArray("MutualInformation")->GetComponent(0, 0);
  // The backend that ran (--backend auto resolved), as the field data says.
  auto* ran = vtkStringArray::SafeDownCast(result->GetFieldData()->GetAbstractArray("Backend"));
  const std::string backend = ran && ran->GetNumberOfValues() > 0
    ? ran->GetValue(0)
    : std::string(vtkInformationAmbientOcclusion::GetBackendName(filter->GetBackend()));
  std::printf("itao: %lld cells, %lld views, %s, %.2f s, I(V,O) = %.6f bits\n",
    static_cast<long long>(result->GetNumberOfCells()),
    static_cast<long long>(filter->GetOutput(1)->GetNumberOfPoints()), backend.c_str(), seconds,
    mi);
  if (!s.Picture.empty())
  {
    std::printf("itao: picture from viewpoint %d; best viewpoint (lowest VMI) %d\n", pictureView,
      FieldInt(result, "BestViewpoint"));
  }
}

int Run(int argc, char* argv[])
{
  SilenceVTK();
  vtkNew<vtkInformationAmbientOcclusion> filter;
  Settings s;
  if (int status = itao::cli::ParseCommandLine(argc, argv, filter, s); status != itao::cli::Continue)
  {
    return status;
  }
  vtkSmartPointer<vtkDataSet> mesh;
  if (int status = CheckFiles(s, filter))
    return status;
  if (int status = ApplyTexture(s, filter))
    return status;
  if (int status = ReadMesh(s, filter, mesh))
    return status;
  MessageTrap trap;
  double seconds = 0.0;
  RunFilter(s, filter, mesh, trap, seconds);
  if (int status = CheckResult(s, filter, mesh, trap))
    return status;
  std::vector<Encoded> files;
  int pictureView = -1;
  if (int status = EncodeOutputs(s, filter, files, pictureView))
    return status;
  std::string error;
  if (!WriteOutputs(files, error))
  {
    return Fail(error);
  }
  if (!s.Quiet)
  {
    PrintSummary(s, filter, seconds, pictureView);
  }
  return 0;
}

} // namespace

/// `std::bad_alloc` anywhere (a reader, the filter, a writer) is a clean
/// error; the temporary output files are removed on the way out.
int main(int argc, char* argv[])
{
  try
  {
    return Run(argc, argv);
  }
  catch (const std::bad_alloc&)
  {
    std::cerr << "itao: out of memory\n";
    return 1;
  }
  catch (const std::exception& e)
  {
    std::cerr << "itao: " << e.what() << "\n";
    return 1;
  }
}
