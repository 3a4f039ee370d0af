// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoCommandLine.h
 * @brief itao's command line: one table of flags (over the option table,
 *        itaoOptionTable.h) that the parser (vtksys::CommandLineArguments),
 *        the help text and `--list-options` come from.
 */
#ifndef itaoCommandLine_h
#define itaoCommandLine_h

#include "vtkSmartPointer.h"

#include <ostream>
#include <string>

class vtkInformationAmbientOcclusion;
class vtkPolyData;

namespace itao
{
namespace cli
{

/// How the .vtp outputs are compressed (--compression).
enum class Compression
{
  None = 0,
  LZ4 = 1,
  ZLib = 2
};

/// --shade, --colormap, --shade-range and --model-texture: shading by the AO.
struct ShadingOptions
{
  std::string Array;        ///< --shade: a point (else cell) array of the input
  int ColorMap = -1;        ///< --colormap; -1: the filter's default
  bool HaveRange = false;   ///< --shade-range given
  double Range[2] = { 0, 1 };
  std::string ModelTexture; ///< --model-texture
};

/// What the command line asks for beyond the filter's options.
struct Settings
{
  std::string Input;
  std::string Output;         ///< -o
  std::string Picture;        ///< --png
  std::string ViewpointsFile; ///< --viewpoints
  std::string WeightsFile;    ///< --weights
  std::string Texture;        ///< --texture
  std::string PictureView = "picture"; ///< --png-view
  std::string PictureArray;   ///< --png-array
  int PictureSize;            ///< --png-size
  int ToonBands;              ///< --toon; 0: off
  int TextureMapping;         ///< --texture-mapping (options::TextureMapping)
  int TextureUp;              ///< --texture-up (options::TextureUpAxis)
  Compression VTPCompression; ///< --compression
  bool Quiet = false;
  bool PictureCells = false;
  bool PictureWireframe = false;
  bool ImportanceGiven = false; ///< --importance on the command line
  double PictureDirection[3] = { 0, 0, 0 }; ///< --png-direction; zero: none
  ShadingOptions Shading;
  vtkSmartPointer<vtkPolyData> CustomPoints; ///< --weights with directions
  Settings();
};

/// Means "go on" from ParseCommandLine.
constexpr int Continue = -1;

/**
 * Reads the command line: the filter's options are set on `filter`, the
 * rest in `settings`. Returns Continue, or the exit status after printing
 * what is to be printed: 0 after --help or --list-options, 2 for a wrong
 * command line (with the reason on stderr).
 */
int ParseCommandLine(
  int argc, char* argv[], vtkInformationAmbientOcclusion* filter, Settings& settings);

/// The help text (--help), made from the table of flags.
void PrintUsage(std::ostream& os);

/**
 * --list-options: one line per option, tab-separated: "option", its
 * property name, its flag (or "-"), its type (boolean, integer, real,
 * choice), default, minimum, maximum (%.17g), its choices
 * ("Name=keyword,...", or "-"), and "filter" or "itao" (only itao has it).
 */
void PrintOptionList(std::ostream& os);

} // namespace cli
} // namespace itao

#endif
