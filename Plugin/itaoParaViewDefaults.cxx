// SPDX-License-Identifier: BSD-3-Clause
#include "itaoParaViewDefaults.h"

#include "vtkCallbackCommand.h"
#include "vtkNew.h"
#include "vtkProcessModule.h"
#include "vtkSMInputProperty.h"
#include "vtkSMPropertyHelper.h"
#include "vtkSMProxy.h"
#include "vtkSMProxyManager.h"
#include "vtkSMSessionProxyManager.h"
#include "vtkSMSettings.h"

#include <cstring>

namespace
{
/// The colour maps of the AO arrays, ParaView's own mechanism for
/// array-specific presets (vtkSMTransferFunctionManager reads
/// ".standard_presets.<array name>" when it creates an array's map).
const char* const AOColorMapSettings = R"json({
  "standard_presets": {
    "InformationAO": "Grayscale",
    "ClassicAO": "Grayscale"
  }
})json";

/// Lighting for a surface coloured by an AO: mostly ambient (the AO is the
/// ambient term), a little diffuse for the shape, no highlight.
constexpr double AOAmbient = 0.6;
constexpr double AODiffuse = 0.4;
constexpr double AOSpecular = 0.0;

bool IsFilterPort0(vtkSMProxy* representation)
{
  auto* input = vtkSMInputProperty::SafeDownCast(representation->GetProperty("Input"));
  if (input == nullptr || input->GetNumberOfProxies() != 1 || input->GetOutputPortForConnection(0) != 0)
  {
    return false;
  }
  vtkSMProxy* producer = input->GetProxy(0);
  return producer != nullptr && producer->GetXMLGroup() != nullptr &&
    std::strcmp(producer->GetXMLGroup(), "filters") == 0 && producer->GetXMLName() != nullptr &&
    std::strcmp(producer->GetXMLName(), "InformationAmbientOcclusion") == 0;
}

/// Sets a double property to value if it exists and still holds `untouched`
/// (ParaView's default), so that values a user or a state file gave stay.
void SetIfUntouched(vtkSMProxy* proxy, const char* name, double untouched, double value)
{
  if (proxy->GetProperty(name) == nullptr)
  {
    return;
  }
  vtkSMPropertyHelper helper(proxy, name);
  if (helper.GetNumberOfElements() == 1 && helper.GetAsDouble() == untouched)
  {
    helper.Set(value);
  }
}

void OnProxyRegistered(vtkObject*, unsigned long, void*, void* callData)
{
  auto* info = static_cast<vtkSMProxyManager::RegisteredProxyInformation*>(callData);
  if (info == nullptr || info->Type != vtkSMProxyManager::RegisteredProxyInformation::PROXY ||
    info->Proxy == nullptr || info->GroupName == nullptr ||
    std::strcmp(info->GroupName, "representations") != 0 || !IsFilterPort0(info->Proxy))
  {
    return;
  }
  vtkSMProxy* representation = info->Proxy;
  if (representation->GetProperty("Ambient") == nullptr ||
    representation->GetProperty("Diffuse") == nullptr)
  {
    return; // not a geometry representation (a spreadsheet, a chart)
  }
  SetIfUntouched(representation, "Ambient", 0.0, AOAmbient);
  SetIfUntouched(representation, "Diffuse", 1.0, AODiffuse);
  SetIfUntouched(representation, "Specular", 0.0, AOSpecular);
  representation->UpdateVTKObjects();
}

vtkCallbackCommand* RegistrationObserver()
{
  static vtkNew<vtkCallbackCommand> observer;
  observer->SetCallback(&OnProxyRegistered);
  return observer;
}

void ObserveSession(vtkSMSessionProxyManager* pxm)
{
  if (pxm != nullptr && !pxm->HasObserver(vtkCommand::RegisterEvent, RegistrationObserver()))
  {
    pxm->AddObserver(vtkCommand::RegisterEvent, RegistrationObserver());
  }
}

void OnActiveSessionChanged(vtkObject* caller, unsigned long, void*, void*)
{
  if (auto* manager = vtkSMProxyManager::SafeDownCast(caller))
  {
    ObserveSession(manager->GetActiveSessionProxyManager());
  }
}
} // namespace

void itaoParaViewDefaultsInitialize()
{
  vtkProcessModule* pm = vtkProcessModule::GetProcessModule();
  if (pm == nullptr ||
    (pm->GetProcessType() != vtkProcessModule::PROCESS_CLIENT &&
      pm->GetProcessType() != vtkProcessModule::PROCESS_BATCH) ||
    !vtkSMProxyManager::IsInitialized())
  {
    return; // a server process: no representations, no colour maps
  }
  static bool settingsAdded = false;
  if (!settingsAdded)
  {
    settingsAdded = vtkSMSettings::GetInstance()->AddCollectionFromString(AOColorMapSettings, 0.0);
  }
  vtkSMProxyManager* manager = vtkSMProxyManager::GetProxyManager();
  static vtkNew<vtkCallbackCommand> sessionObserver;
  if (!manager->HasObserver(vtkSMProxyManager::ActiveSessionChanged, sessionObserver))
  {
    sessionObserver->SetCallback(&OnActiveSessionChanged);
    manager->AddObserver(vtkSMProxyManager::ActiveSessionChanged, sessionObserver);
  }
  ObserveSession(manager->GetActiveSessionProxyManager());
}
