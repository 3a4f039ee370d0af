// SPDX-License-Identifier: BSD-3-Clause
#include "itaoMessageTrap.h"

#include "vtkCommand.h"
#include "vtkObject.h"

namespace itao
{

std::string VTKMessageText(const void* data)
{
  std::string text = data ? static_cast<const char*>(data) : "";
  const auto pos = text.find("): ");
  if (pos != std::string::npos)
  {
    text = text.substr(pos + 3);
  }
  for (char& c : text)
  {
    c = c == '\n' || c == '\r' ? ' ' : c;
  }
  while (!text.empty() && text.back() == ' ')
  {
    text.pop_back();
  }
  return text;
}

MessageTrap::MessageTrap()
{
  this->ErrorCommand->SetClientData(this);
  this->ErrorCommand->SetCallback([](vtkObject*, unsigned long, void* cd, void* data) {
    auto* self = static_cast<MessageTrap*>(cd);
    if (self->FirstError.empty() && data)
    {
      self->FirstError = VTKMessageText(data);
    }
  });
  this->WarningCommand->SetClientData(this);
  this->WarningCommand->SetCallback([](vtkObject*, unsigned long, void* cd, void* data) {
    if (data)
    {
      static_cast<MessageTrap*>(cd)->Warnings.push_back(VTKMessageText(data));
    }
  });
}

void MessageTrap::Watch(vtkObject* o)
{
  o->AddObserver(vtkCommand::ErrorEvent, this->ErrorCommand);
}

void MessageTrap::WatchWarnings(vtkObject* o)
{
  o->AddObserver(vtkCommand::WarningEvent, this->WarningCommand);
}

} // namespace itao
