// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoParaViewDefaults.h
 * @brief What ParaView shows after Apply: the plugin's load-time initializer.
 *
 * ParaView 5.11's XML hints choose a filter's representation type and view per
 * output port, but not its colour map or its lighting. This initializer
 * (paraview_add_plugin INITIALIZERS, run when the plugin loads, in the GUI, in
 * pvpython and in pvbatch alike) adds the rest:
 *
 * - a settings collection of priority 0 (ParaView's own built-in defaults use
 *   the same; site and user settings, priority 1 and above, override it) that
 *   gives the arrays InformationAO and ClassicAO the "Grayscale" preset
 *   (`standard_presets`), so their colour map is black (occluded) to white
 *   (exposed) instead of Cool to Warm;
 * - an observer of each session's proxy registrations that, on a new surface
 *   representation of the filter's port 0, changes the lighting from
 *   ParaView's default (Ambient 0, Diffuse 1) to Ambient 0.6, Diffuse 0.4,
 *   Specular 0: the AO is the ambient term, so most of the light must come
 *   from it; a little diffuse light keeps the shape readable, and no
 *   highlight whitens occluded regions. Only properties still at ParaView's
 *   defaults are changed, so a state file or a user's settings keep theirs.
 *
 * The viewpoint sphere (port 1) is kept out of the view by the XML hint
 * `<View type="None" port="1"/>`, which needs no code.
 */
#ifndef itaoParaViewDefaults_h
#define itaoParaViewDefaults_h

/// Installs the defaults above; safe to call more than once, and a no-op on
/// server processes (no proxies there).
void itaoParaViewDefaultsInitialize();

#endif
