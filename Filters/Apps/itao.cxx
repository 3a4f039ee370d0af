// SPDX-License-Identifier: BSD-3-Clause
// itao: information-theoretic ambient occlusion of a mesh, from the command line.
#include "vtkInformationAmbientOcclusion.h"

#include "itaoAtomicFile.h"
#include "itaoInput.h"
#include "itaoPicture.h"
#include "itaoShading.h"
#include "itaoTexture.h"
#include "itaoTypes.h"

#include "vtkCallbackCommand.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkDataSet.h"
#include "vtkDataSetAttributes.h"
#include "vtkDataSetReader.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkOBJReader.h"
#include "vtkObjectFactory.h"
#include "vtkOutputWindow.h"
#include "vtkLogger.h"
#include "vtkPLYReader.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkPolyDataWriter.h"
#include "vtkSTLReader.h"
#include "vtkSmartPointer.h"
#include "vtkStringArray.h"
#include "vtkTriangleFilter.h"
#include "vtkXMLImageDataReader.h"
#include "vtkXMLPolyDataReader.h"
#include "vtkXMLRectilinearGridReader.h"
#include "vtkXMLStructuredGridReader.h"
#include "vtkXMLUnstructuredGridReader.h"
#include "vtkXMLPolyDataWriter.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <new>
#include <sstream>
#include <initializer_list>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

namespace
{

const char* Usage =
  "usage: itao INPUT -o OUTPUT [options]\n"
  "Information-theoretic ambient occlusion of a polygonal mesh, or of the outer surface of\n"
  "any data set (the output is then that surface).\n"
  "  INPUT                 .obj .ply .stl .vtp (polygonal data), .vtu .vts .vtr .vti (VTK XML\n"
  "                        unstructured, structured, rectilinear grid, image), .vtk (legacy,\n"
  "                        any data set type)\n"
  "  -o, --output FILE     .vtp or .vtk (all arrays), or .ply (AO as vertex colour and quality)\n"
  "  --png FILE            picture of the mesh shaded by the point InformationAO, seen from\n"
  "                        above, upright (see --png-view, --up); .png or .jpg\n"
  "  --png-size N          picture side in pixels (default 800)\n"
  "  --viewpoints FILE     also write the viewpoint sphere (VMI, p(v), ...) as .vtp\n"
  "  --subdivision S       viewpoint icosphere level 0..5 (default 3: 642 viewpoints)\n"
  "  --resolution R        image side per viewpoint, 16..4096 (default 256)\n"
  "  --backend B           osmesa (default), embree, crosscheck or egl (GPU via EGL)\n"
  "  --distance D          camera distance in bounding-sphere radii (default 3)\n"
  "  --orthographic        orthographic cameras (default perspective)\n"
  "  --pixel-count         count pixels as 1 instead of their solid angle\n"
  "  --area-estimator E    analytic (default: projected area of each triangle x the\n"
  "                        visibility of its sample points) or pixels (count the pixels)\n"
  "  --cull-back-faces     back faces are invisible\n"
  "  --importance M        projected-area (default), uniform, best-views, salient-views, custom\n"
  "  --best-views N        views selected by best-views/salient-views (default 4)\n"
  "  --importance-floor F  share of p(V) held by the views not selected (0..1, default 0.01)\n"
  "  --selection-threshold R  stop the best-view selection once I(merged view, O) <= R I(V,O)\n"
  "                        (0..1, default 0: always --best-views views)\n"
  "  --weights FILE        custom importance (implies --importance custom): one weight per\n"
  "                        line (one per viewpoint, in the order of the viewpoint output),\n"
  "                        or 'x y z w' per line (a view direction and its importance, added\n"
  "                        to the nearest viewpoint), or 'x y z w r g b' (also a colour in\n"
  "                        [0, 1]: colour AO from these colours, in place of --texture; with\n"
  "                        another --importance only the colours are used)\n"
  "  --saliency            also output the polygonal saliency (cell and point 'Saliency')\n"
  "  --png-view V          picture from: picture (default: the lowest-VMI view 10 to 50 degrees\n"
  "                        above the horizon), best (the lowest VMI) or a viewpoint index\n"
  "  --up X,Y,Z            the scene's up direction for pictures (default 0,1,0; 0,0,1 for Z-up)\n"
  "  --clip P              percent of the surface area clipped at each end of the PMI before\n"
  "                        normalising (0..49, default 1; 0: the paper's min-max)\n"
  "  --entropic-index Q    Tsallis index 0.1..3 (default 1: Shannon)\n"
  "  --threads N           threads for the Embree backend (default 0: all)\n"
  "  --texture FILE        colour AO from a PNG/JPEG/TIFF/BMP environment texture on the\n"
  "                        viewpoint sphere; --png then shows the colour AO\n"
  "  --texture-mapping M   equirectangular (default) or cubemap (horizontal 4x3 cross)\n"
  "  --texture-up A        the texture's up axis: +x -x +y -y +z -z (default +z)\n"
  "  --toon N              --png with N-band cel shading (headlight) times the (colour) AO\n"
  "  --classic-ao          also compute classic (ray-traced, Embree) AO: arrays 'ClassicAO'\n"
  "  --classic-ao-samples N  rays per cell for --classic-ao (default 256)\n"
  "  --classic-ao-max-distance D  rays longer than D (input units) are unoccluded (0: infinite)\n"
  "  --png-array NAME      --png shaded by this point array (grey, [0,1]), e.g. ClassicAO\n"
  "  --png-cells           --png shaded by the cell array (flat per cell) instead of the points\n"
  "  --png-wireframe       --png shows the triangles' edges (black on white) instead\n"
  "  --png-direction X,Y,Z --png from the viewpoint nearest this direction from the centre\n"
  "  --shade ARRAY         colour a point (else cell) array through --colormap and multiply\n"
  "                        by the point InformationAO: point array 'ShadedScalar' (RGB)\n"
  "  --colormap NAME       cool-to-warm (default), viridis, inferno or grayscale\n"
  "  --shade-range LO,HI   the values at the colour map's ends (default: the array's range)\n"
  "  --model-texture FILE  the model's texture (PNG/JPEG) at the points' texture coordinates\n"
  "                        times the point InformationAO: point array 'ShadedTexture' (RGB);\n"
  "                        --png then shows ShadedScalar, else ShadedTexture\n"
  "  -q, --quiet           no progress bar, no summary and no warnings\n"
  "  -h, --help            this text\n"
  "Outputs are written completely or not at all (see Documentation/Reliability.md).\n"
  "Exit status: 0 success, 1 failure (nothing written), 2 wrong command line.\n";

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

/// A VTK message without the source location VTK prefixes, on one line.
std::string MessageText(const void* data)
{
  std::string text = data ? static_cast<const char*>(data) : "";
  const auto pos = text.find("): ");
  if (pos != std::string::npos)
  {
    text = text.substr(pos + 3);
  }
  while (!text.empty() && (text.back() == '\n' || text.back() == ' '))
  {
    text.pop_back();
  }
  std::replace(text.begin(), text.end(), '\n', ' ');
  return text;
}

/// Collects the error and warning texts of VTK objects instead of printing them.
struct MessageTrap
{
  std::string First;                 // the first error
  std::vector<std::string> Warnings; // with WatchWarnings
  vtkNew<vtkCallbackCommand> Command;
  vtkNew<vtkCallbackCommand> WarningCommand;
  MessageTrap()
  {
    this->Command->SetClientData(this);
    this->Command->SetCallback([](vtkObject*, unsigned long, void* cd, void* data) {
      auto* self = static_cast<MessageTrap*>(cd);
      if (self->First.empty() && data)
      {
        self->First = MessageText(data);
      }
    });
    this->WarningCommand->SetClientData(this);
    this->WarningCommand->SetCallback([](vtkObject*, unsigned long, void* cd, void* data) {
      if (data)
      {
        static_cast<MessageTrap*>(cd)->Warnings.push_back(MessageText(data));
      }
    });
  }
  void Watch(vtkObject* o)
  {
    o->AddObserver(vtkCommand::ErrorEvent, this->Command);
  }
  /// Also the warnings: they can explain a run that computed nothing.
  void WatchWarnings(vtkObject* o)
  {
    o->AddObserver(vtkCommand::WarningEvent, this->WarningCommand);
  }
};

int Fail(const std::string& message)
{
  std::cerr << "itao: " << message << "\n";
  return 1;
}

/**
 * The .ply output in memory (binary little-endian): points with the point
 * InformationAO as grey colour and quality; polygons as they are, strips as
 * triangles, vertices and lines dropped. A polygon of more than 255 vertices
 * is written as its triangles (vtkPolygon::Triangulate): the face list's
 * count is a uchar, as VTK's (and ParaView's) PLY reader keeps it in one
 * whatever the header says (an int count of 300 reads back as 44).
 */
std::string EncodePLY(vtkPolyData* pd)
{
  vtkDataArray* ao = pd->GetPointData()->GetArray("InformationAO");
  std::vector<vtkIdType> faceIds; // all faces' ids, one after another
  std::vector<vtkIdType> faceSizes;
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
      for (vtkIdType k = 0; k + 2 < n; ++k)
      {
        const bool even = k % 2 == 0;
        faceIds.insert(faceIds.end(),
          { ids->GetId(even ? k : k + 1), ids->GetId(even ? k + 1 : k), ids->GetId(k + 2) });
        faceSizes.push_back(3);
      }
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

/**
 * For --png-cells and --png-wireframe: every triangle of `mesh` with points of
 * its own, carrying the cell value of `arrayName` (cells) or, for the
 * wireframe, the corner colours (1,0,0), (0,1,0), (0,0,1) in `arrayName`, so
 * that an interpolated colour is a barycentric coordinate.
 */
vtkSmartPointer<vtkPolyData> ExplodeTriangles(vtkPolyData* mesh, const char* arrayName, bool wireframe)
{
  vtkNew<vtkTriangleFilter> tri;
  tri->SetInputData(mesh);
  tri->PassVertsOff();
  tri->PassLinesOff();
  tri->Update();
  vtkPolyData* t = tri->GetOutput();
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

/// Parses "X,Y,Z" for `option` into `v`; false (with a message) otherwise.
bool ParseVector(const std::string& option, const std::string& text, double v[3])
{
  char end = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf%c", v, v + 1, v + 2, &end) != 3 ||
    !std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
  {
    std::cerr << "itao: " << option << " needs X,Y,Z, got '" << text << "'\n";
    return false;
  }
  return true;
}

/// The value of an integer field of `data` (-1 when it has none).
int FieldInt(vtkDataObject* data, const char* name)
{
  vtkDataArray* a = data->GetFieldData()->GetArray(name);
  return a && a->GetNumberOfTuples() > 0 ? static_cast<int>(a->GetComponent(0, 0)) : -1;
}

/**
 * The viewpoint of --png: `name` "picture" (the field PictureViewpoint: the
 * lowest-VMI view above the horizon of ViewUp), "best" (BestViewpoint, the
 * lowest VMI), or a 0-based index; a non-zero `direction` overrides it with
 * the viewpoint nearest to it.
 */
bool PictureView(vtkDataObject* result, vtkPolyData* views, const std::string& name,
  const double direction[3], int& view, std::string& error)
{
  const vtkIdType nv = views->GetNumberOfPoints();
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
    // The viewpoints sit at centre + d * direction on an icosphere, whose
    // directions average to zero: their offsets from the mean are directions.
    std::vector<double> offsets(3 * static_cast<std::size_t>(nv));
    double c[3] = { 0, 0, 0 }, x[3];
    for (vtkIdType v = 0; v < nv; ++v)
    {
      views->GetPoint(v, &offsets[3 * v]);
      for (int k = 0; k < 3; ++k)
        c[k] += offsets[3 * v + k] / nv;
    }
    for (vtkIdType v = 0; v < nv; ++v)
    {
      for (int k = 0; k < 3; ++k)
        x[k] = offsets[3 * v + k] -= c[k];
      const double len = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
      for (int k = 0; k < 3; ++k)
        offsets[3 * v + k] /= len;
    }
    view = static_cast<int>(itao::NearestDirection(offsets, direction));
  }
  return true;
}

/// Renders the output mesh shaded by its point InformationAO from viewpoint
/// `bestView`, `up` up in the image (or by another point array, grey or RGB; `toonBands` > 0: cel shaded; `wireframe`:
/// the mesh from ExplodeTriangles drawn as its edges), encoded in `bytes` in
/// the format of the extension of `fileName`.
bool RenderAOPicture(vtkPolyData* mesh, vtkPolyData* viewpoints, int bestView, double distance,
  const double up[3], int size, const std::string& fileName, std::vector<uint8_t>& bytes,
  std::string& error,
  const char* arrayName = "InformationAO", int toonBands = 0, bool wireframe = false)
{
  vtkDataArray* ao = mesh->GetPointData()->GetArray(arrayName);
  if (!ao || !viewpoints || bestView < 0 || bestView >= viewpoints->GetNumberOfPoints())
  {
    error = "no result to picture";
    return false;
  }
  // The viewpoints sit at centre + distance * radius * direction on an
  // icosphere, whose directions average to zero.
  const vtkIdType nv = viewpoints->GetNumberOfPoints();
  double c[3] = { 0, 0, 0 }, x[3];
  for (vtkIdType v = 0; v < nv; ++v)
  {
    viewpoints->GetPoint(v, x);
    for (int k = 0; k < 3; ++k)
    {
      c[k] += x[k] / nv;
    }
  }
  viewpoints->GetPoint(bestView, x);
  const double dir[3] = { x[0] - c[0], x[1] - c[1], x[2] - c[2] };
  const double radius =
    std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]) / distance;

  vtkNew<vtkTriangleFilter> tri;
  tri->SetInputData(mesh);
  tri->PassVertsOff();
  tri->PassLinesOff();
  tri->Update();
  vtkPolyData* t = tri->GetOutput();
  itao::Scene scene;
  const vtkIdType np = t->GetNumberOfPoints();
  scene.Points.resize(3 * np);
  std::vector<float> rgb(3 * np);
  vtkDataArray* tao = t->GetPointData()->GetArray(arrayName);
  const int comp = tao && tao->GetNumberOfComponents() >= 3 ? 1 : 0; // RGB or grey
  // 8-bit colours (ShadedScalar, ShadedTexture, ColorAO) are 0..255.
  const double scale = tao && tao->GetDataType() == VTK_UNSIGNED_CHAR ? 1.0 / 255.0 : 1.0;
  for (vtkIdType p = 0; p < np; ++p)
  {
    t->GetPoint(p, x);
    for (int k = 0; k < 3; ++k)
    {
      const double v = (x[k] - c[k]) / radius;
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
  const itao::Camera cam =
    itao::MakeCamera(dir, distance, itao::Projection::Perspective, size, up);
  std::vector<uint8_t> pixels;
  const bool rendered = toonBands > 0
    ? itao::RenderToonPicture(scene, rgb, cam, toonBands, pixels, error)
    : itao::RenderColoredPicture(scene, rgb, cam, pixels, error);
  if (rendered && wireframe)
  {
    BarycentricToWireframe(pixels);
  }
  return rendered && itao::EncodePicture(Extension(fileName), pixels, size, size, bytes, error);
}

/**
 * Reads --weights: one number per line (per-viewpoint weights), or four
 * (direction x y z and importance, given to the filter's input port 1), or
 * seven (also the colour r g b in [0, 1] there, as the point array Color).
 * Blank lines and lines starting with '#' are skipped.
 */
bool ReadWeights(const std::string& file, vtkInformationAmbientOcclusion* filter,
  vtkSmartPointer<vtkPolyData>& points)
{
  std::ifstream in(file);
  if (!in)
  {
    std::cerr << "itao: cannot read the weights file " << file << "\n";
    return false;
  }
  std::vector<std::vector<double>> rows;
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line))
  {
    ++lineNo;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#')
    {
      continue;
    }
    std::vector<double> row;
    const char* c = line.c_str();
    char* end = nullptr;
    for (;;)
    {
      while (*c == ' ' || *c == '\t' || *c == ',' || *c == '\r')
      {
        ++c;
      }
      if (!*c)
      {
        break;
      }
      const double v = std::strtod(c, &end);
      if (end == c)
      {
        std::cerr << "itao: " << file << ":" << lineNo << ": not a number: " << c << "\n";
        return false;
      }
      row.push_back(v); // NaN and negative values are reported by the filter
      c = end;
    }
    if (row.size() != 1 && row.size() != 4 && row.size() != 7)
    {
      std::cerr << "itao: " << file << ":" << lineNo << ": expected 1 number (a weight), 4 "
                << "(x y z importance) or 7 (x y z importance r g b), got " << row.size() << "\n";
      return false;
    }
    if (!rows.empty() && row.size() != rows[0].size())
    {
      std::cerr << "itao: " << file << ":" << lineNo
                << ": mixes lines of different kinds (weights, directions, colours)\n";
      return false;
    }
    for (std::size_t k = 4; k < row.size(); ++k)
    {
      if (!(row[k] >= 0.0 && row[k] <= 1.0))
      {
        std::cerr << "itao: " << file << ":" << lineNo << ": colour " << row[k]
                  << " is not in [0, 1]\n";
        return false;
      }
    }
    rows.push_back(row);
  }
  if (rows.empty())
  {
    std::cerr << "itao: the weights file " << file << " holds no weights\n";
    return false;
  }
  if (rows[0].size() == 1)
  {
    filter->SetNumberOfViewpointWeights(static_cast<int>(rows.size()));
    for (std::size_t v = 0; v < rows.size(); ++v)
    {
      filter->SetViewpointWeight(static_cast<int>(v), rows[v][0]);
    }
    return true;
  }
  vtkNew<vtkPoints> pts;
  vtkNew<vtkDoubleArray> imp;
  imp->SetName("Importance");
  vtkNew<vtkDoubleArray> color;
  color->SetName("Color");
  color->SetNumberOfComponents(3);
  for (const auto& r : rows)
  {
    pts->InsertNextPoint(r[0], r[1], r[2]);
    imp->InsertNextValue(r[3]);
    if (r.size() == 7)
    {
      color->InsertNextTuple(&r[4]);
    }
  }
  points = vtkSmartPointer<vtkPolyData>::New();
  points->SetPoints(pts);
  points->GetPointData()->AddArray(imp);
  if (rows[0].size() == 7)
  {
    points->GetPointData()->AddArray(color);
  }
  return true;
}


/// --shade, --colormap, --shade-range and --model-texture: shading by the AO.
struct ShadingOptions
{
  std::string Array;        ///< --shade: a point (else cell) array of the input
  int ColorMap = -1;        ///< --colormap; -1: the filter's default (Cool to Warm)
  bool HaveRange = false;   ///< --shade-range given
  double Range[2] = { 0, 1 };
  std::string ModelTexture; ///< --model-texture
};

/**
 * If argv[i] is a shading option, reads it and its value into `o` (i moves
 * on to the value) and returns 1; returns 0 if it is not one, -1 after
 * printing why a value is bad.
 */
int ParseShadingOption(int& i, int argc, char* argv[], ShadingOptions& o)
{
  const std::string a = argv[i];
  if (a != "--shade" && a != "--colormap" && a != "--shade-range" && a != "--model-texture")
  {
    return 0;
  }
  if (i + 1 >= argc)
  {
    std::cerr << "itao: " << a << " needs a value\n";
    return -1;
  }
  const std::string v = argv[++i];
  if (a == "--shade")
  {
    o.Array = v;
  }
  else if (a == "--model-texture")
  {
    o.ModelTexture = v;
  }
  else if (a == "--colormap")
  {
    itao::ColorMap map;
    if (!itao::ColorMapFromName(v, map))
    {
      std::cerr << "itao: unknown colour map '" << v
                << "' (cool-to-warm, viridis, inferno, grayscale)\n";
      return -1;
    }
    o.ColorMap = static_cast<int>(map);
  }
  else
  {
    char* end = nullptr;
    const char* s = v.c_str();
    o.Range[0] = std::strtod(s, &end);
    const bool comma = end && *end == ',';
    if (comma)
    {
      o.Range[1] = std::strtod(end + 1, &end);
    }
    if (!comma || !end || *end || !std::isfinite(o.Range[0]) || !std::isfinite(o.Range[1]) ||
      !(o.Range[0] < o.Range[1]))
    {
      std::cerr << "itao: --shade-range needs LO,HI with LO < HI, got '" << v << "'\n";
      return -1;
    }
    o.HaveRange = true;
  }
  return 1;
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

/**
 * A whole-token decimal number: no leading blank, nothing after it, finite
 * (no nan or inf), not hexadecimal; `integer`: digits only (an optional sign),
 * within long long.
 */
bool ParseNumber(const char* text, bool integer, double& value)
{
  if (!text || !*text || std::isspace(static_cast<unsigned char>(*text)) ||
    std::strpbrk(text, "xX") != nullptr)
  {
    return false;
  }
  char* end = nullptr;
  errno = 0;
  if (integer)
  {
    const long long v = std::strtoll(text, &end, 10);
    value = static_cast<double>(v);
    return *end == 0 && errno != ERANGE;
  }
  value = std::strtod(text, &end);
  return *end == 0 && std::isfinite(value);
}

/// The range of an option as the usage states it: "16..4096".
std::string RangeText(double lo, double hi)
{
  std::ostringstream s;
  s << lo << ".." << hi;
  return s.str();
}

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

/// The .vtp (XML, all arrays) or .vtk (legacy binary) output in memory.
bool EncodeVTK(vtkPolyData* pd, bool xml, std::string& bytes, std::string& error)
{
  if (xml)
  {
    vtkNew<vtkXMLPolyDataWriter> w;
    w->SetInputData(pd);
    w->WriteToOutputStringOn();
    if (!w->Write() || w->GetErrorCode() != 0)
    {
      error = "the VTK XML writer failed";
      return false;
    }
    bytes = w->GetOutputString();
    return true;
  }
  vtkNew<vtkPolyDataWriter> w;
  w->SetInputData(pd);
  w->SetFileTypeToBinary();
  w->WriteToOutputStringOn();
  if (!w->Write() || w->GetErrorCode() != 0)
  {
    error = "the VTK legacy writer failed";
    return false;
  }
  bytes = w->GetOutputStdString();
  return true;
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

int Run(int argc, char* argv[]);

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

namespace
{
int Run(int argc, char* argv[])
{
  vtkNew<SilentOutputWindow> silent;
  vtkOutputWindow::SetInstance(silent);
  vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  std::string input, output, png, viewpointsFile;
  int pngSize = 800;
  std::string texture;
  int textureMapping = 0, textureUp = 4, toonBands = 0;
  bool quiet = false;
  std::string pngViewName = "picture";
  std::string pngArray;
  bool pngCells = false, pngWireframe = false;
  double pngDirection[3] = { 0, 0, 0 };
  vtkNew<vtkInformationAmbientOcclusion> filter;
  vtkSmartPointer<vtkPolyData> customPoints;
  ShadingOptions shading;

  auto need = [&](int& i) -> const char* {
    if (i + 1 >= argc)
    {
      std::cerr << "itao: " << argv[i] << " needs a value\n" << Usage;
      std::exit(2);
    }
    return argv[++i];
  };
  // A keyword value among `choices`, case-insensitive: its index; else the
  // message "unknown <what> '<value>' (<choices>)" and exit status 2.
  auto keyword = [&](int& i, const char* what, std::initializer_list<const char*> choices) {
    const std::string m = Lower(need(i));
    std::size_t k = 0;
    for (const char* c : choices)
    {
      if (m == c)
      {
        return k;
      }
      ++k;
    }
    std::string list;
    for (const char* c : choices)
    {
      list += (list.empty() ? "" : ", ") + std::string(c);
    }
    std::cerr << "itao: unknown " << what << " '" << m << "' (" << list << ")\n";
    std::exit(2);
  };
  // A number for option argv[i] within [lo, hi]: anything else is refused with
  // the option and its range, exit status 2 (never clamped).
  auto numberIn = [&](int& i, bool isInteger, double lo, double hi) {
    const char* name = argv[i];
    const char* s = need(i);
    double v = 0.0;
    const bool parsed = ParseNumber(s, isInteger, v);
    if (!parsed || v < lo || v > hi)
    {
      std::cerr << "itao: " << name << " needs " << (isInteger ? "an integer" : "a number")
                << " in " << RangeText(lo, hi) << ", got '" << s << "'\n";
      std::exit(2);
    }
    return v;
  };
  auto real = [&](int& i, double lo, double hi) { return numberIn(i, false, lo, hi); };
  auto integer = [&](int& i, int lo, int hi) { return static_cast<int>(numberIn(i, true, lo, hi)); };
  bool importanceGiven = false;
  std::string weightsFile;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help")
    {
      std::cout << Usage;
      return 0;
    }
    else if (a == "-o" || a == "--output")
      output = need(i);
    else if (a == "--png")
      png = need(i);
    else if (a == "--viewpoints")
      viewpointsFile = need(i);
    else if (a == "--png-size")
      pngSize = integer(i, 16, 4096);
    else if (a == "--subdivision")
      filter->SetViewpointSubdivision(integer(i, filter->GetViewpointSubdivisionMinValue(),
        filter->GetViewpointSubdivisionMaxValue()));
    else if (a == "--resolution")
      filter->SetResolution(
        integer(i, filter->GetResolutionMinValue(), filter->GetResolutionMaxValue()));
    else if (a == "--distance")
      filter->SetDistanceFactor(
        real(i, filter->GetDistanceFactorMinValue(), filter->GetDistanceFactorMaxValue()));
    else if (a == "--orthographic")
      filter->SetProjectionToOrthographic();
    else if (a == "--pixel-count")
      filter->SetPixelWeighting(vtkInformationAmbientOcclusion::PIXEL_COUNT);
    else if (a == "--area-estimator")
    {
      const int estimators[] = { vtkInformationAmbientOcclusion::ANALYTIC,
        vtkInformationAmbientOcclusion::PIXELS };
      filter->SetAreaEstimator(estimators[keyword(i, "area estimator", { "analytic", "pixels" })]);
    }
    else if (a == "--cull-back-faces")
      filter->CullBackFacesOn();
    else if (a == "--best-views")
      filter->SetNumberOfBestViews(integer(i, filter->GetNumberOfBestViewsMinValue(),
        filter->GetNumberOfBestViewsMaxValue()));
    else if (a == "--importance-floor")
      filter->SetImportanceFloor(
        real(i, filter->GetImportanceFloorMinValue(), filter->GetImportanceFloorMaxValue()));
    else if (a == "--selection-threshold")
      filter->SetViewSelectionThreshold(real(i, filter->GetViewSelectionThresholdMinValue(),
        filter->GetViewSelectionThresholdMaxValue()));
    else if (a == "--saliency")
      filter->ComputeSaliencyOn();
    else if (a == "--png-view")
    {
      pngViewName = need(i);
    }
    else if (a == "--weights")
    {
      weightsFile = need(i);
      if (const std::string why = itao::InputFileProblem(weightsFile); !why.empty())
      {
        std::cerr << "itao: cannot read the weights file " << weightsFile << ": " << why << "\n";
        return 2;
      }
      if (!ReadWeights(weightsFile, filter, customPoints))
      {
        return 2;
      }
    }
    else if (a == "--clip")
      filter->SetNormalizationClip(
        real(i, filter->GetNormalizationClipMinValue(), filter->GetNormalizationClipMaxValue()));
    else if (a == "--entropic-index")
      filter->SetEntropicIndex(
        real(i, filter->GetEntropicIndexMinValue(), filter->GetEntropicIndexMaxValue()));
    else if (a == "--threads")
      filter->SetNumberOfThreads(
        integer(i, filter->GetNumberOfThreadsMinValue(), filter->GetNumberOfThreadsMaxValue()));
    else if (a == "--classic-ao")
      filter->ComputeClassicAOOn();
    else if (a == "--classic-ao-samples")
      filter->SetClassicAOSamples(integer(i, filter->GetClassicAOSamplesMinValue(),
        filter->GetClassicAOSamplesMaxValue()));
    else if (a == "--classic-ao-max-distance")
      filter->SetClassicAOMaxDistance(real(i, filter->GetClassicAOMaxDistanceMinValue(),
        filter->GetClassicAOMaxDistanceMaxValue()));
    else if (a == "--png-array")
      pngArray = need(i);
    else if (a == "--png-cells")
      pngCells = true;
    else if (a == "--png-wireframe")
      pngWireframe = true;
    else if (a == "--png-direction")
    {
      if (!ParseVector(a, need(i), pngDirection))
      {
        return 2;
      }
    }
    else if (a == "--up")
    {
      double up[3];
      if (!ParseVector(a, need(i), up) || (up[0] == 0 && up[1] == 0 && up[2] == 0))
      {
        std::cerr << "itao: --up needs a non-zero direction\n";
        return 2;
      }
      filter->SetViewUp(up);
    }
    else if (a == "-q" || a == "--quiet")
      quiet = true;
    else if (a == "--texture")
      texture = need(i);
    else if (a == "--toon")
      toonBands = integer(i, 1, 64);
    else if (a == "--texture-mapping")
      textureMapping = static_cast<int>(keyword(i, "texture mapping", { "equirectangular", "cubemap" }));
    else if (a == "--texture-up")
    {
      const std::string m = Lower(need(i));
      const char* const axes[6] = { "+x", "-x", "+y", "-y", "+z", "-z" };
      textureUp = -1;
      for (int k = 0; k < 6; ++k)
        if (m == axes[k] || (m.size() == 1 && m[0] == axes[k][1] && k % 2 == 0))
          textureUp = k;
      if (textureUp < 0)
      {
        std::cerr << "itao: unknown texture up axis '" << m << "' (+x -x +y -y +z -z)\n";
        return 2;
      }
    }
    else if (a == "--backend")
    {
      const int backends[] = { vtkInformationAmbientOcclusion::OSMESA,
        vtkInformationAmbientOcclusion::EMBREE, vtkInformationAmbientOcclusion::CROSS_CHECK,
        vtkInformationAmbientOcclusion::EGL };
      filter->SetBackend(
        backends[keyword(i, "backend", { "osmesa", "embree", "crosscheck", "egl" })]);
    }
    else if (a == "--importance")
    {
      const int modes[] = { vtkInformationAmbientOcclusion::PROJECTED_AREA,
        vtkInformationAmbientOcclusion::UNIFORM, vtkInformationAmbientOcclusion::BEST_VIEWS,
        vtkInformationAmbientOcclusion::SALIENT_VIEWS, vtkInformationAmbientOcclusion::CUSTOM };
      filter->SetImportanceMode(modes[keyword(i, "importance",
        { "projected-area", "uniform", "best-views", "salient-views", "custom" })]);
      importanceGiven = true;
    }
    else if (const int shadingOption = ParseShadingOption(i, argc, argv, shading))
    {
      if (shadingOption < 0)
      {
        return 2;
      }
    }
    else if (!a.empty() && a[0] == '-')
    {
      std::cerr << "itao: unknown option " << a << "\n" << Usage;
      return 2;
    }
    else if (input.empty())
      input = a;
    else
    {
      std::cerr << "itao: more than one input (" << input << ", " << a << ")\n";
      return 2;
    }
  }
  if (input.empty() || output.empty())
  {
    std::cerr << Usage;
    return 2;
  }
  const std::string outExt = Extension(output);
  if (outExt != ".vtp" && outExt != ".vtk" && outExt != ".ply")
  {
    return Fail("output must be .vtp, .vtk or .ply: " + output);
  }
  if (!png.empty() && Extension(png) != ".png" && Extension(png) != ".jpg" &&
    Extension(png) != ".jpeg")
  {
    return Fail("picture must be .png or .jpg: " + png);
  }
  if (int status = ResolveWeightsImportance(filter, weightsFile, importanceGiven, customPoints))
  {
    return status;
  }
  {
    std::vector<OutputFile> outputs = { { "-o", output } };
    if (!viewpointsFile.empty())
      outputs.push_back({ "--viewpoints", viewpointsFile });
    if (!png.empty())
      outputs.push_back({ "--png", png });
    std::vector<OutputFile> inputs = { { "input", input } };
    if (!weightsFile.empty())
      inputs.push_back({ "--weights", weightsFile });
    if (!texture.empty())
      inputs.push_back({ "--texture", texture });
    if (!shading.ModelTexture.empty())
      inputs.push_back({ "--model-texture", shading.ModelTexture });
    if (int status = CheckOutputs(outputs, inputs))
    {
      return status;
    }
  }

  if (!texture.empty())
  {
    // The user asked for colour: a bad texture is an error before any work.
    itao::EnvironmentTexture check;
    std::string why = itao::InputFileProblem(texture);
    if (!why.empty())
    {
      return Fail("cannot read the texture " + texture + ": " + why);
    }
    if (!check.Load(texture, static_cast<itao::TextureMapping>(textureMapping), textureUp, why))
    {
      return Fail(why);
    }
    filter->SetColorTextureFileName(texture.c_str());
    filter->SetTextureMapping(textureMapping);
    filter->SetTextureUpAxis(textureUp);
  }

  if (const std::string why = itao::InputFileProblem(input); !why.empty())
  {
    return Fail("cannot read " + input + ": " + why);
  }
  struct stat st;
  if (stat(input.c_str(), &st) != 0 || st.st_size == 0)
  {
    return Fail(input + " is empty");
  }

  // Read (see itaoInput.h: ITAO's own readers, or VTK's in a child process).
  const std::string inExt = Extension(input);
  std::string readError;
  vtkSmartPointer<vtkDataSet> inputData = itao::ReadInputFile(input, inExt, readError);
  vtkDataSet* mesh = inputData;
  if (!mesh)
  {
    return Fail(readError.rfind("unknown input format", 0) == 0
        ? readError
        : "cannot read " + input + ": " + readError);
  }
  if (std::string why = NoSurfaceReason(mesh); !why.empty())
  {
    return Fail(input + why);
  }

  {
    std::string why;
    if (!ApplyShadingOptions(shading, mesh, filter, why))
    {
      return Fail(why);
    }
  }

  // Compute.
  MessageTrap filterErrors;
  filterErrors.Watch(filter);
  filterErrors.WatchWarnings(filter);
  vtkNew<vtkCallbackCommand> bar;
  const bool tty = !quiet && isatty(STDERR_FILENO);
  bar->SetCallback([](vtkObject*, unsigned long, void*, void* data) {
    const double p = *static_cast<double*>(data);
    const int width = 40, filled = static_cast<int>(p * width + 0.5);
    std::fprintf(stderr, "\r[%.*s%*s] %3d%%", filled, "########################################",
      width - filled, "", static_cast<int>(p * 100 + 0.5));
    std::fflush(stderr);
  });
  if (tty)
  {
    filter->AddObserver(vtkCommand::ProgressEvent, bar);
  }
  filter->SetInputData(mesh);
  if (customPoints)
  {
    filter->SetViewpointImportanceData(customPoints);
  }
  const auto t0 = std::chrono::steady_clock::now();
  filter->Update();
  const double seconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (tty)
  {
    std::fprintf(stderr, "\r%*s\r", 48, "");
  }
  vtkPolyData* result = filter->GetOutput(0);
  if (filterErrors.First.empty() && !vtkPolyData::SafeDownCast(mesh) &&
    result->GetNumberOfPolys() + result->GetNumberOfStrips() == 0)
  {
    return Fail("the outer surface of " + input + " holds no polygons (a " +
      mesh->GetClassName() + " of " + std::to_string(mesh->GetNumberOfCells()) +
      " cells without faces)");
  }
  if (!filterErrors.First.empty() || !result->GetCellData()->GetArray("PMI") ||
    !result->GetFieldData()->GetArray("MutualInformation"))
  {
    std::string why = filterErrors.First.empty() ? "the filter produced no result" : filterErrors.First;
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
    for (const std::string& w : filterErrors.Warnings)
    {
      why += (why.empty() ? "" : " ") + w;
    }
    return Fail("nothing computed for " + input + ": " +
      (why.empty() ? std::string("no viewpoint sees the mesh") : why));
  }
  if (!quiet)
  {
    for (const std::string& w : filterErrors.Warnings)
    {
      std::cerr << "itao: warning: " << w << "\n";
    }
  }

  // Every output in memory first, then all written or none (WriteOutputs).
  std::string error;
  int pictureView = -1;
  if (!PictureView(result, filter->GetOutput(1), pngViewName, pngDirection, pictureView, error))
  {
    return Fail(error);
  }
  std::vector<std::pair<std::string, std::string>> files(1);
  files[0].first = output;
  if (outExt == ".ply")
  {
    files[0].second = EncodePLY(result);
  }
  else if (!EncodeVTK(result, outExt == ".vtp", files[0].second, error))
  {
    return Fail("cannot write " + output + ": " + error);
  }
  if (!viewpointsFile.empty())
  {
    files.emplace_back(viewpointsFile, std::string());
    if (!EncodeVTK(filter->GetOutput(1), true, files.back().second, error))
    {
      return Fail("cannot write " + viewpointsFile + ": " + error);
    }
  }
  if (!png.empty())
  {
    const bool colour = result->GetPointData()->GetArray("ColorAOFloat") != nullptr;
    vtkPointData* arrays = result->GetPointData();
    const std::string shade = !pngArray.empty() ? pngArray
      : arrays->GetArray("ShadedScalar")        ? "ShadedScalar"
      : arrays->GetArray("ShadedTexture")       ? "ShadedTexture"
      : colour                                  ? "ColorAOFloat"
                                                : "InformationAO";
    // The filter skips cells with point ids out of range but passes them on.
    vtkSmartPointer<vtkPolyData> pictured = itao::WithValidPolygonsOnly(result);
    if (pngCells || pngWireframe)
    {
      if (pngCells && !result->GetCellData()->GetArray(shade.c_str()))
      {
        return Fail("--png-cells: no cell array '" + shade + "'");
      }
      pictured = ExplodeTriangles(pictured, shade.c_str(), pngWireframe);
    }
    else if (!result->GetPointData()->GetArray(shade.c_str()))
    {
      return Fail("--png-array: no point array '" + shade + "'");
    }
    std::vector<uint8_t> bytes;
    if (!RenderAOPicture(pictured, filter->GetOutput(1), pictureView, filter->GetDistanceFactor(),
          filter->GetViewUp(), pngSize, png, bytes, error, shade.c_str(), toonBands, pngWireframe))
    {
      return Fail("picture " + png + ": " + error);
    }
    files.emplace_back(png, std::string(bytes.begin(), bytes.end()));
  }
  if (!WriteOutputs(files, error))
  {
    return Fail(error);
  }
  if (!quiet)
  {
    const double mi = result->GetFieldData()->GetArray("MutualInformation")->GetComponent(0, 0);
    std::printf("itao: %lld cells, %lld views, %s, %.2f s, I(V,O) = %.6f bits\n",
      static_cast<long long>(result->GetNumberOfCells()),
      static_cast<long long>(filter->GetOutput(1)->GetNumberOfPoints()),
      vtkInformationAmbientOcclusion::GetBackendName(filter->GetBackend()), seconds, mi);
    if (!png.empty())
    {
      std::printf("itao: picture from viewpoint %d; best viewpoint (lowest VMI) %d\n", pictureView,
        FieldInt(result, "BestViewpoint"));
    }
  }
  return 0;
}
} // namespace
