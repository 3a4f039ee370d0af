// placeholder: implemented by the Embree backend work
#include "itaoVisibility.h"
namespace itao
{
std::unique_ptr<VisibilityBackend> CreateEmbreeBackend(int, std::string& error)
{
  error = "Embree backend not implemented yet";
  return nullptr;
}
}
