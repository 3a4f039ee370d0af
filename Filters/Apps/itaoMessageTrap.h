// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoMessageTrap.h
 * @brief Collects the error and warning texts of VTK objects instead of
 *        letting VTK print them, each on one line without VTK's source
 *        location prefix.
 */
#ifndef itaoMessageTrap_h
#define itaoMessageTrap_h

#include "vtkCallbackCommand.h"
#include "vtkNew.h"

#include <string>
#include <vector>

class vtkObject;

namespace itao
{

/**
 * A VTK message as one line: the text after VTK's "file (line): " prefix,
 * with line breaks (\n, \r) as spaces and no trailing spaces. Null: "".
 */
std::string VTKMessageText(const void* data);

/// Observes ErrorEvent (and, with WatchWarnings, WarningEvent) of VTK objects.
class MessageTrap
{
public:
  MessageTrap();
  MessageTrap(const MessageTrap&) = delete;
  MessageTrap& operator=(const MessageTrap&) = delete;

  /// Keeps the first error `o` raises from now on.
  void Watch(vtkObject* o);
  /// Also keeps every warning `o` raises: they can explain a run that computed nothing.
  void WatchWarnings(vtkObject* o);

  /// The first error of the watched objects (VTKMessageText), or "" when none.
  const std::string& GetFirstError() const { return this->FirstError; }
  /// The warnings of the objects given to WatchWarnings, in order.
  const std::vector<std::string>& GetWarnings() const { return this->Warnings; }

private:
  std::string FirstError;
  std::vector<std::string> Warnings;
  vtkNew<vtkCallbackCommand> ErrorCommand;
  vtkNew<vtkCallbackCommand> WarningCommand;
};

} // namespace itao

#endif
