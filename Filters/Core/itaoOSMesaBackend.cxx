// placeholder: implemented by the OSMesa backend work
#include "itaoVisibility.h"
namespace itao
{
std::unique_ptr<VisibilityBackend> CreateOSMesaBackend(std::string& error)
{
  error = "OSMesa backend not implemented yet";
  return nullptr;
}
}
