<?xml version="1.0" ?>
<!-- TestPluginApplyGUI: the filter applied in the ParaView GUI as a user does it. Played by ctest:
     paraview, test-script this file, data-directory this folder, exit; under run_under_xvfb.sh.
     The Python shell runs TestPluginApplyGUI_open.py (the plugin, a mesh shown and selected), then
     Filters > Alphabetical > Information Ambient Occlusion and the properties panel's Apply, with
     no settings, then TestPluginApplyGUI.py checks what the GUI shows and ends the application. -->
<pqevents>
  <pqevent object="pqClientMainWindow/menubar/menu_View" command="activate" arguments="Python Shell" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/runScriptButton" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/PythonShellRunScriptDialog" command="filesSelected" arguments="$PARAVIEW_DATA_ROOT/TestPluginApplyGUI_open.py" />
  <pqevent object="pqClientMainWindow/menubar" command="activate" arguments="menuFilters" />
  <pqevent object="pqClientMainWindow/menubar/menuFilters/Alphabetical" command="activate" arguments="InformationAmbientOcclusion" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/runScriptButton" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/PythonShellRunScriptDialog" command="filesSelected" arguments="$PARAVIEW_DATA_ROOT/TestPluginApplyGUI.py" />
</pqevents>
