// SPDX-License-Identifier: BSD-3-Clause
// itao: information-theoretic ambient occlusion of a mesh, from the command line.
#include "vtkInformationAmbientOcclusion.h"

#include "itaoInput.h"
#include "itaoPicture.h"
#include "itaoTexture.h"
#include "itaoTypes.h"

#include "vtkCallbackCommand.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkDataSet.h"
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
  "  --weights FILE        custom importance: one weight per line (one per viewpoint, in the\n"
  "                        order of the viewpoint output), or 'x y z w' per line (a view\n"
  "                        direction and its importance, added to the nearest viewpoint),\n"
  "                        or 'x y z w r g b' (also a colour in [0, 1]: colour AO from these\n"
  "                        colours, in any importance mode, in place of --texture)\n"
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
  "  -q, --quiet           no progress bar and no summary\n"
  "  -h, --help            this text\n";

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

/// Collects the error and warning texts of VTK objects instead of printing them.
struct MessageTrap
{
  std::string First;
  vtkNew<vtkCallbackCommand> Command;
  MessageTrap()
  {
    this->Command->SetClientData(this);
    this->Command->SetCallback([](vtkObject*, unsigned long, void* cd, void* data) {
      auto* self = static_cast<MessageTrap*>(cd);
      if (self->First.empty() && data)
      {
        std::string text = static_cast<const char*>(data);
        // VTK prefixes the source location; keep the message itself.
        const auto pos = text.find("): ");
        if (pos != std::string::npos)
        {
          text = text.substr(pos + 3);
        }
        while (!text.empty() && (text.back() == '\n' || text.back() == ' '))
        {
          text.pop_back();
        }
        self->First = text;
      }
    });
  }
  void Watch(vtkObject* o)
  {
    o->AddObserver(vtkCommand::ErrorEvent, this->Command);
  }
};

int Fail(const std::string& message)
{
  std::cerr << "itao: " << message << "\n";
  return 1;
}

bool WritePLY(vtkPolyData* pd, const std::string& fileName, std::string& error)
{
  vtkDataArray* ao = pd->GetPointData()->GetArray("InformationAO");
  // Faces: polygons as they are, strips as triangles; vertices and lines dropped.
  std::vector<std::vector<vtkIdType>> faces;
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < pd->GetNumberOfCells(); ++c)
  {
    const int type = pd->GetCellType(c);
    pd->GetCellPoints(c, ids);
    const vtkIdType n = ids->GetNumberOfIds();
    if (type == VTK_TRIANGLE_STRIP)
    {
      for (vtkIdType k = 0; k + 2 < n; ++k)
      {
        if (k % 2 == 0)
        {
          faces.push_back({ ids->GetId(k), ids->GetId(k + 1), ids->GetId(k + 2) });
        }
        else
        {
          faces.push_back({ ids->GetId(k + 1), ids->GetId(k), ids->GetId(k + 2) });
        }
      }
    }
    else if (n >= 3 && n <= 255 &&
      (type == VTK_TRIANGLE || type == VTK_QUAD || type == VTK_POLYGON))
    {
      faces.emplace_back(ids->GetPointer(0), ids->GetPointer(0) + n);
    }
  }
  std::ofstream out(fileName, std::ios::binary);
  if (!out)
  {
    error = "cannot write " + fileName;
    return false;
  }
  const vtkIdType np = pd->GetNumberOfPoints();
  out << "ply\nformat binary_little_endian 1.0\ncomment InformationAO by itao: colour = grey AO, "
         "quality = AO in [0,1]\n"
      << "element vertex " << np << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty float quality\n"
      << "element face " << faces.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (vtkIdType p = 0; p < np; ++p)
  {
    double x[3];
    pd->GetPoint(p, x);
    const float xf[3] = { static_cast<float>(x[0]), static_cast<float>(x[1]),
      static_cast<float>(x[2]) };
    const float q = ao ? static_cast<float>(ao->GetComponent(p, 0)) : 0.0f;
    const unsigned char g =
      static_cast<unsigned char>(std::lround(std::min(std::max(q, 0.0f), 1.0f) * 255.0f));
    out.write(reinterpret_cast<const char*>(xf), sizeof(xf));
    out.put(static_cast<char>(g)).put(static_cast<char>(g)).put(static_cast<char>(g));
    out.write(reinterpret_cast<const char*>(&q), sizeof(q));
  }
  for (const auto& f : faces)
  {
    out.put(static_cast<char>(f.size()));
    for (vtkIdType id : f)
    {
      const int32_t i = static_cast<int32_t>(id);
      out.write(reinterpret_cast<const char*>(&i), sizeof(i));
    }
  }
  if (!out)
  {
    error = "failed writing " + fileName;
    return false;
  }
  return true;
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
/// the mesh from ExplodeTriangles drawn as its edges).
bool WriteAOPicture(vtkPolyData* mesh, vtkPolyData* viewpoints, int bestView, double distance,
  const double up[3], int size, const std::string& fileName, std::string& error,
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
  for (vtkIdType p = 0; p < np; ++p)
  {
    t->GetPoint(p, x);
    for (int k = 0; k < 3; ++k)
    {
      const double v = (x[k] - c[k]) / radius;
      scene.Points[3 * p + k] = std::isfinite(v) ? static_cast<float>(v) : 0.0f;
      rgb[3 * p + k] = tao ? static_cast<float>(tao->GetComponent(p, comp * k)) : 0.0f;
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
  return rendered &&
    itao::WritePicture(fileName, pixels, size, size, error);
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

} // namespace

int main(int argc, char* argv[])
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
  auto number = [&](int& i) {
    const char* name = argv[i];
    const char* s = need(i);
    char* end = nullptr;
    const double v = std::strtod(s, &end);
    if (!end || *end || !std::isfinite(v))
    {
      std::cerr << "itao: " << name << " needs a number, got '" << s << "'\n";
      std::exit(2);
    }
    return v;
  };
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
      pngSize = std::max(16, std::min(4096, static_cast<int>(number(i))));
    else if (a == "--subdivision")
      filter->SetViewpointSubdivision(static_cast<int>(number(i)));
    else if (a == "--resolution")
      filter->SetResolution(static_cast<int>(number(i)));
    else if (a == "--distance")
      filter->SetDistanceFactor(number(i));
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
      filter->SetNumberOfBestViews(static_cast<int>(number(i)));
    else if (a == "--importance-floor")
      filter->SetImportanceFloor(number(i));
    else if (a == "--selection-threshold")
      filter->SetViewSelectionThreshold(number(i));
    else if (a == "--saliency")
      filter->ComputeSaliencyOn();
    else if (a == "--png-view")
    {
      pngViewName = need(i);
    }
    else if (a == "--weights")
    {
      const std::string file = need(i);
      if (!ReadWeights(file, filter, customPoints))
      {
        return 2;
      }
    }
    else if (a == "--clip")
      filter->SetNormalizationClip(number(i));
    else if (a == "--entropic-index")
      filter->SetEntropicIndex(number(i));
    else if (a == "--threads")
      filter->SetNumberOfThreads(static_cast<int>(number(i)));
    else if (a == "--classic-ao")
      filter->ComputeClassicAOOn();
    else if (a == "--classic-ao-samples")
      filter->SetClassicAOSamples(static_cast<int>(number(i)));
    else if (a == "--classic-ao-max-distance")
      filter->SetClassicAOMaxDistance(number(i));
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
      toonBands = std::max(1, std::min(64, static_cast<int>(number(i))));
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

  if (!texture.empty())
  {
    // The user asked for colour: a bad texture is an error before any work.
    itao::EnvironmentTexture check;
    std::string why;
    if (!check.Load(texture, static_cast<itao::TextureMapping>(textureMapping), textureUp, why))
    {
      return Fail(why);
    }
    filter->SetColorTextureFileName(texture.c_str());
    filter->SetTextureMapping(textureMapping);
    filter->SetTextureUpAxis(textureUp);
  }

  struct stat st;
  if (stat(input.c_str(), &st) != 0 || !S_ISREG(st.st_mode) || access(input.c_str(), R_OK) != 0)
  {
    return Fail("cannot read " + input + ": no such file");
  }
  if (st.st_size == 0)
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

  // Compute.
  MessageTrap filterErrors;
  filterErrors.Watch(filter);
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

  // Write.
  std::string error;
  if (outExt == ".ply")
  {
    if (!WritePLY(result, output, error))
    {
      return Fail(error);
    }
  }
  else
  {
    bool written = false;
    if (outExt == ".vtp")
    {
      vtkNew<vtkXMLPolyDataWriter> w;
      w->SetInputData(result);
      w->SetFileName(output.c_str());
      written = w->Write() != 0 && w->GetErrorCode() == 0;
    }
    else
    {
      vtkNew<vtkPolyDataWriter> w;
      w->SetInputData(result);
      w->SetFileName(output.c_str());
      w->SetFileTypeToBinary();
      written = w->Write() != 0 && w->GetErrorCode() == 0;
    }
    if (!written)
    {
      std::remove(output.c_str());
      return Fail("cannot write " + output);
    }
  }
  int pictureView = -1;
  if (!PictureView(result, filter->GetOutput(1), pngViewName, pngDirection, pictureView, error))
  {
    return Fail(error);
  }
  if (!viewpointsFile.empty())
  {
    vtkNew<vtkXMLPolyDataWriter> w;
    w->SetInputData(filter->GetOutput(1));
    w->SetFileName(viewpointsFile.c_str());
    if (!w->Write() || w->GetErrorCode() != 0)
    {
      std::remove(output.c_str());
      return Fail("cannot write " + viewpointsFile);
    }
  }
  if (!png.empty())
  {
    const bool colour = result->GetPointData()->GetArray("ColorAOFloat") != nullptr;
    const std::string shade =
      !pngArray.empty() ? pngArray : (colour ? "ColorAOFloat" : "InformationAO");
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
    if (!WriteAOPicture(pictured, filter->GetOutput(1), pictureView, filter->GetDistanceFactor(),
          filter->GetViewUp(), pngSize, png, error, shade.c_str(), toonBands, pngWireframe))
    {
      return Fail("picture " + png + ": " + error);
    }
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
