"""The PyVista example of Documentation/Python.md, and its picture.

    python Documentation/examples/pyvista_ambient_occlusion.py Data/bunny.obj OUT.png

Renders off screen (PyPI VTK picks OSMesa or EGL when there is no display).
"""

import sys

import pyvista as pv

import itao  # noqa: F401  (mesh.itao also works without it, through the entry point)

mesh = pv.read(sys.argv[1])
# The filter's options are keywords: the Embree backend, 642 viewpoints (the default).
ao = mesh.itao.ambient_occlusion(backend="embree")
print(f"I(V,O) = {ao.field_data['MutualInformation'][0]:.4f} bits, "
      f"best view {ao.field_data['BestViewpoint'][0]}")

# Chain with PyVista's own filters: the smooth point AO, then the most occluded cells.
occluded = ao.threshold(0.35, scalars="InformationAO", preference="cell", invert=True)

plotter = pv.Plotter(off_screen=True, window_size=(960, 480), shape=(1, 2), border=False)
plotter.add_mesh(ao, scalars="InformationAO", cmap="gray", clim=(0, 1), show_scalar_bar=False,
                 smooth_shading=True, lighting=False)
plotter.add_text("InformationAO (point)", font_size=10)
plotter.view_xy()
plotter.subplot(0, 1)
plotter.add_mesh(ao, color="lightgrey", opacity=0.3)
plotter.add_mesh(occluded, scalars="PMI", cmap="inferno", preference="cell",
                 scalar_bar_args={"title": "PMI (bits)", "position_x": 0.3, "width": 0.4})
plotter.add_text("cells with InformationAO < 0.35", font_size=10)
plotter.view_xy()
plotter.link_views()
plotter.screenshot(sys.argv[2])
