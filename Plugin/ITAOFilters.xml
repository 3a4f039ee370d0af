<ServerManagerConfiguration>
  <!--
    The ParaView proxy of vtkInformationAmbientOcclusion.

    Adding a property: put it in the block of the group it belongs to (each
    block starts with a "== group ==" comment), give it a domain and a
    <Documentation> that states its meaning and its default, mark expert ones
    panel_visibility="advanced", and list it in the matching <PropertyGroup>
    at the end. The defaults here must equal the class's.
  -->
  <ProxyGroup name="filters">
    <SourceProxy name="InformationAmbientOcclusion"
                 class="vtkInformationAmbientOcclusion"
                 label="Information Ambient Occlusion">
      <Documentation
        long_help="Information-theoretic ambient occlusion of a polygonal mesh: the polygonal mutual information PMI of each cell in the channel between the viewpoints of an icosphere around the mesh and its polygons, and InformationAO = 1 - normalised PMI."
        short_help="Information-theoretic ambient occlusion (PMI, VMI) of a polygonal mesh.">
The filter renders the mesh from every vertex of an icosphere of viewpoints
around it (642 by default) into images whose pixels hold the id of the visible
cell, and builds the information channel between the viewpoints V and the
polygons O (González, Sbert and Feixas, An Information-Theoretic Ambient
Occlusion): p(o|v) is the normalised visible projected area of cell o seen from
v, p(v) the importance of viewpoint v, p(o) = sum_v p(v) p(o|v).

Output port 0 (the mesh) carries the cell arrays PMI (bits; NaN for cells never
seen), InformationAO (0..1, 1 = fully exposed) and VisibleArea, the point
arrays InformationAO and PMI, and the field data MutualInformation I(V,O),
BestViewpoint, PictureViewpoint, ViewUp and Backend. After Apply it is shown
coloured by the point InformationAO through a grey map, lit mostly by ambient
light (Ambient 0.6, Diffuse 0.4), and the viewpoint sphere is not shown.
Output port 1 (Viewpoints) is the viewpoint sphere with the point arrays VMI
(viewpoint mutual information; the best view has the lowest),
ViewpointProbability p(v), ViewpointEntropy and ProjectedArea.
      </Documentation>

      <OutputPort name="Mesh" index="0">
        <Documentation>The input mesh with the PMI, InformationAO and VisibleArea arrays.</Documentation>
      </OutputPort>
      <OutputPort name="Viewpoints" index="1">
        <Documentation>The viewpoint sphere: one point per camera position, with VMI, ViewpointProbability, ViewpointEntropy and ProjectedArea.</Documentation>
      </OutputPort>

      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkDataSet" />
          <DataType value="vtkCompositeDataSet" child_match="any">
            <DataType value="vtkDataSet" />
          </DataType>
        </DataTypeDomain>
        <Documentation>
Any data set: a polygonal mesh (vtkPolyData) is used as it is; any other data
set (an unstructured grid after Clip or Threshold, an image, a structured or
rectilinear grid) is replaced by its outer surface, extracted as ParaView's
Extract Surface does (point and cell data passed through), and the output is
that surface with the arrays. A multiblock/partitioned data set forms one
scene that occludes itself (each block gets its own polydata back). Polygons,
quads and triangle strips are triangulated internally and their results
mapped back to the original cells; vertices and lines get NaN PMI. In
parallel, the interfaces between the pieces of a grid split across the ranks
(RedistributeDataSet) are left out of the surface.
        </Documentation>
      </InputProperty>

      <InputProperty name="ViewpointImportance"
                     label="Viewpoint Importance"
                     port_index="1"
                     command="SetInputConnection"
                     null_on_empty="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet"/>
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" number_of_components="1" optional="1"/>
        <Documentation>
          Optional. Custom importance: points whose direction from the bounding-sphere centre is a
          view direction (or, with CustomViewpointPositionsAbsolute, absolute positions such as the
          filter's own viewpoint output), with a one-component point array named Importance. Each
          point's importance is added to its nearest viewpoint. Used when ImportanceMode is Custom;
          takes precedence over ViewpointWeights. A point array Color (RGB or RGBA; unsigned char
          0..255 or float 0..1) on the points gives the viewpoint colours of the colour AO instead
          of the Color Texture, in any ImportanceMode: each viewpoint takes the mean colour of the
          points nearest to it, or the colour of its nearest point.
        </Documentation>
        <Hints>
          <Optional/>
        </Hints>
      </InputProperty>

      <!-- == Viewpoints == -->
      <IntVectorProperty name="ViewpointSubdivision"
                         label="Viewpoint Subdivision"
                         command="SetViewpointSubdivision"
                         number_of_elements="1"
                         default_values="3">
        <IntRangeDomain name="range" min="0" max="5" />
        <Documentation>
Icosphere subdivision level of the viewpoint sphere: 0, 1, 2, 3, 4, 5 give 12,
42, 162, 642, 2562, 10242 viewpoints. Default 3 (642 viewpoints, as in the
paper). Time grows with the number of viewpoints; 2 (162) is enough for a
preview, 4 smooths the AO of very occluded regions.
        </Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="DistanceFactor"
                            label="Distance Factor"
                            command="SetDistanceFactor"
                            number_of_elements="1"
                            default_values="3.0"
                            panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="1.001" max="1000" />
        <Documentation>
Camera distance from the centre of the bounding sphere, in bounding-sphere
radii (1.001 to 1000). Default 3. Every camera looks at the centre with a
frustum that just contains the bounding sphere. Large values approach an
orthographic projection.
        </Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty name="Projection"
                         command="SetProjection"
                         number_of_elements="1"
                         default_values="0"
                         panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Perspective" />
          <Entry value="1" text="Orthographic" />
        </EnumerationDomain>
        <Documentation>
Camera projection: Perspective (default) or Orthographic. Orthographic cameras
see every direction of the object at the same scale (all pixels weigh the
same).
        </Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="ViewUp"
                            label="View Up"
                            command="SetViewUp"
                            number_of_elements="3"
                            default_values="0 1 0"
                            panel_visibility="advanced">
        <Documentation>
The up direction of the scene (default 0 1 0, ParaView's convention; use
0 0 1 for Z-up data). It changes no measure: it orients the cameras built for
a person (the best-view camera, pictures) and chooses the field
PictureViewpoint, the lowest-VMI view 10 to 50 degrees above the horizon.
        </Documentation>
      </DoubleVectorProperty>

      <!-- == Visibility == -->
      <IntVectorProperty name="Resolution"
                         command="SetResolution"
                         number_of_elements="1"
                         default_values="256">
        <IntRangeDomain name="range" min="16" max="4096" />
        <Documentation>
Side in pixels of the image rendered from each viewpoint (16 to 4096). Default
256: with the Analytic area estimator that is within 0.02 RMS of InformationAO
at four times the resolution on the Stanford bunny. Lower it (64, 128) for
previews; with the Pixels estimator raise it (512 and more) for meshes whose
cells are smaller than a pixel. Above the GL renderbuffer limit the OSMesa
backend renders in tiles.
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="PixelWeighting"
                         label="Pixel Weighting"
                         command="SetPixelWeighting"
                         number_of_elements="1"
                         default_values="0"
                         panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="SolidAngle" />
          <Entry value="1" text="PixelCount" />
        </EnumerationDomain>
        <Documentation>
How a pixel counts in the visible area a(o,v): SolidAngle (default; the
pixel's solid angle seen from the viewpoint, the area on the sphere of
directions) or PixelCount (every pixel counts 1, as the paper's implementation
did; choose it to reproduce the paper's numbers).
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="AreaEstimator"
                         label="Area Estimator"
                         command="SetAreaEstimator"
                         number_of_elements="1"
                         default_values="1"
                         panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Pixels" />
          <Entry value="1" text="Analytic" />
        </EnumerationDomain>
        <Documentation>
How the visible area a(o,v) of a cell is measured in each view's id image.
Analytic (default): the cell's exact projected area (in the units of Pixel
Weighting) times the fraction of its sample points (one per pixel footprint,
the centroid for triangles smaller than a pixel) that the image shows as
visible; cells smaller than a pixel get their true area in every view that
sees them, so PMI converges at a lower Resolution. Pixels: every pixel adds its
weight to the cell it shows (the paper's method); cells smaller than a pixel
are hit in a random subset of the views, which biases their PMI upwards.
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="CullBackFaces"
                         label="Cull Back Faces"
                         command="SetCullBackFaces"
                         number_of_elements="1"
                         default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
When on, back faces are invisible on any mesh. Default off: both sides of a
polygon count where they can be seen. On a closed mesh with consistently
outward normals the filter culls back faces by itself (a back face of a closed
surface is never the first hit); turn this on for an open mesh whose normals
face the viewer, so that the inside of thin walls does not count.
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="Backend"
                         command="SetBackend"
                         number_of_elements="1"
                         default_values="4">
        <EnumerationDomain name="enum">
          <Entry value="0" text="OSMesa" />
          <Entry value="1" text="Embree" />
          <Entry value="2" text="CrossCheck" />
          <Entry value="3" text="EGL" />
          <Entry value="4" text="Auto" />
        </EnumerationDomain>
        <Documentation>
The visibility backend that produces the cell-id images: Auto (default: EGL
when the EGL backend renders on a hardware GPU, else Embree; decided once per
process), OSMesa (the reference rasteriser: software OpenGL 3.3 on a thread of
its own, so ParaView's own rendering is untouched), Embree (ray casting on the
CPU cores), CrossCheck (OSMesa and Embree; the OSMesa result is output, with
the field arrays CrossCheckPixelAgreement, CrossCheckMaxPMIDifference and
CrossCheckPMICorrelation) or EGL (the same GL code on an EGL context: an
NVIDIA GPU on a headless server when there is one, else Mesa's software EGL).
The field array Backend names the backend that ran.
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="NumberOfThreads"
                         label="Number Of Threads"
                         command="SetNumberOfThreads"
                         number_of_elements="1"
                         default_values="0"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="1024" />
        <Documentation>
Threads of the Embree backend (0 to 1024). Default 0: all hardware threads.
Lower it to leave cores to other work.
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="VisibilityCacheSize"
                         label="Visibility Cache Size"
                         command="SetVisibilityCacheSize"
                         number_of_elements="1"
                         default_values="512"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="65536" />
        <Documentation>
Memory budget in MiB (0 to 65536) for what the second pass (the per-view
measures, which need the final p(o)) keeps of each view: its sparse histogram,
with the Analytic estimator one bit per one-sample triangle (6.9 MB for the
bunny, 89 MB for 1.1 million triangles); past that, on a fine mesh, one bit
per sample point (the histograms are rebuilt from them exactly); past both the
views are rendered a second time. Default 512. Raise it for very large meshes
if memory allows, to avoid the second rendering.
        </Documentation>
      </IntVectorProperty>

      <!-- Interactive tuning: the visibility kept across executions, preview -->
      <IntVectorProperty name="Preview"
                         label="Preview"
                         command="SetPreview"
                         number_of_elements="1"
                         default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
While tuning: at most 162 viewpoints (Viewpoint Subdivision 2) and a
resolution of at most 128, about a sixteenth of the default run's work (the
viewpoint count stays with Custom importance). Off by default; turn it off
for the final result. ParaView 5.11 cannot stop a running filter (its progress bar's abort
button stays disabled), so a short run is the way to keep Apply responsive.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="VisibilityReuseMemory"
                         label="Visibility Reuse Memory"
                         command="SetVisibilityReuseMemory"
                         number_of_elements="1"
                         default_values="256"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="65536" />
        <Documentation>
MiB (0 to 65536, default 256) the filter may keep of the visibility its last
run measured, and its results (15.5 MiB on the bunny). While the geometry and the visibility
settings (viewpoints, distance, projection, resolution, pixel weighting, area
estimator, culling, backend, visibility cache size, preview) stay the same,
Apply renders nothing: a change of the normalisation, the importance, the
entropic index, the colour texture, saliency, view up or the shading, and a
time step that changes only attributes, recompute every array from it,
identical to a fresh run (the normalisation, view up and the shading alone
without reading the views again). The field data's VisibilityReused, ExecutionSeconds
and VisibilityCacheBytes say what happened. 0 keeps nothing; CrossCheck keeps
nothing.
        </Documentation>
      </IntVectorProperty>
      <Property name="ReleaseVisibility"
                label="Release Visibility"
                command="ReleaseVisibility"
                panel_widget="command_button"
                panel_visibility="advanced">
        <Documentation>
Frees the kept visibility now (the next Apply renders every view).
        </Documentation>
      </Property>

      <!-- == Importance == -->
      <IntVectorProperty name="ImportanceMode"
                         label="Importance Mode"
                         command="SetImportanceMode"
                         number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="ProjectedArea" />
          <Entry value="1" text="Uniform" />
          <Entry value="2" text="BestViews" />
          <Entry value="3" text="SalientViews" />
          <Entry value="4" text="Custom" />
        </EnumerationDomain>
        <Documentation>
The viewpoint importance p(v): ProjectedArea (default; proportional to the
projected area of the whole object seen from v, as in the paper), Uniform
(every viewpoint the same), BestViews (the NumberOfBestViews views chosen
greedily: the lowest VMI first, then each view that makes the merged view
closest to p(O); the others weighted by Importance Floor), SalientViews (the
same, driven by mesh saliency) or Custom (user weights: Viewpoint Weights, or
the Viewpoint Importance input).
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="NumberOfBestViews"
                         label="Number Of Best Views"
                         command="SetNumberOfBestViews"
                         number_of_elements="1"
                         default_values="4">
        <IntRangeDomain name="range" min="1" max="64" />
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="ImportanceMode" values="2 3" />
        </Hints>
        <Documentation>
Number of views (1 to 64) that BestViews and SalientViews select. Default 4.
        </Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="ImportanceFloor"
                            label="Importance Floor"
                            command="SetImportanceFloor"
                            number_of_elements="1"
                            default_values="0.01"
                            panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="ImportanceMode" values="2 3" />
        </Hints>
        <Documentation>
Share of the total viewpoint importance p(V) that the views BestViews and
SalientViews do not select hold together (0 to 1, shared equally); the selected
views share the rest. Default 0.01: almost all importance on the selected
views at any number of viewpoints. At 0 the cells that no selected view sees
get no information at all.
        </Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="ViewSelectionThreshold"
                            label="View Selection Threshold"
                            command="SetViewSelectionThreshold"
                            number_of_elements="1"
                            default_values="0"
                            panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="ImportanceMode" values="2 3" />
        </Hints>
        <Documentation>
BestViews and SalientViews stop selecting views before Number Of Best Views
once the merged selected viewpoint v_hat has I(v_hat, O) at or below this
fraction of I(V, O), as in the paper's reference method (0 to 1). Default 0:
always Number Of Best Views views.
        </Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty name="ComputeSaliency"
                         command="SetComputeSaliency"
                         number_of_elements="1"
                         default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>
          Also output the polygonal saliency (cell and point array Saliency, bits in [0, 1]): the
          mean Jensen-Shannon divergence between p(V|o) of a cell and of each neighbour sharing an
          edge. Always on for SalientViews. Default off. One more pass over the views; about 60 MB
          per million cells.
        </Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="ViewpointWeights"
                            command="SetViewpointWeight"
                            set_number_command="SetNumberOfViewpointWeights"
                            use_index="1"
                            repeat_command="1"
                            number_of_elements_per_command="1"
                            number_of_elements="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>
          Custom importance as one weight per viewpoint (10 * 4^ViewpointSubdivision + 2 values, in
          the order of the viewpoint output): finite, non-negative, not all zero. Used when
          ImportanceMode is Custom and the Viewpoint Importance input is not connected. From
          pvpython: filter.ViewpointWeights = [w0, w1, ...].
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="ImportanceMode" value="4"/>
        </Hints>
      </DoubleVectorProperty>

      <IntVectorProperty name="CustomViewpointPositionsAbsolute"
                         command="SetCustomViewpointPositionsAbsolute"
                         number_of_elements="1"
                         default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>
          Off (default): the Viewpoint Importance points are directions from the bounding-sphere
          centre. On: they are absolute positions (for example the filter's viewpoint output) and
          the centre is subtracted first.
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="ImportanceMode" value="4"/>
        </Hints>
      </IntVectorProperty>

      <!-- == Output == -->
      <DoubleVectorProperty name="NormalizationClip"
                            label="Normalization Clip (%)"
                            command="SetNormalizationClip"
                            number_of_elements="1"
                            default_values="1.0">
        <DoubleRangeDomain name="range" min="0" max="49" />
        <Documentation>
Percent (0 to 49) of the visible surface's area whose PMI is clipped at each
end before it is normalised to InformationAO = 1 - clamp((PMI - lo) /
max(hi - lo, 0.5 bit)); each cell weighs its area. Default 1: a few barely
visible cells (a small part hidden in a cavity, faces seen through a crack)
cannot wash out the contrast of the rest. 0 is the paper's plain min-max.
        </Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="EntropicIndex"
                            label="Entropic Index"
                            command="SetEntropicIndex"
                            number_of_elements="1"
                            default_values="1.0"
                            panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.1" max="3" />
        <Documentation>
The Havrda-Charvat/Tsallis entropic index q (0.1 to 3). Default 1: Shannon's
mutual information. For q other than 1 the arrays GeneralizedPMI,
GeneralizedVMI and the field GeneralizedMutualInformation are added and
InformationAO comes from the generalised measure; q above 1 stresses the most
visible cells, below 1 the rarely seen ones.
        </Documentation>
      </DoubleVectorProperty>

      <!-- == Color Ambient Occlusion == -->
      <StringVectorProperty name="ColorTextureFileName"
                            label="Color Texture"
                            command="SetColorTextureFileName"
                            number_of_elements="1"
                            default_values=""
                            panel_visibility="default">
        <FileListDomain name="files"/>
        <Hints>
          <FileChooser extensions="png jpg jpeg tif tiff bmp"
                       file_description="Environment textures (PNG, JPEG, TIFF, BMP)"/>
          <AcceptAnyFile/>
        </Hints>
        <Documentation>
          Colour ambient occlusion: a PNG, JPEG, TIFF or BMP image (8- or 16-bit, grey or colour,
          alpha ignored) warped onto the viewpoint sphere gives each viewpoint a colour c(v), and
          each channel a gets I_a(o) = sum_v I(o,v) (1 - c_a(v)), normalised with one scale common
          to the three channels and inverted like InformationAO (a black texture gives
          ColorAO = InformationAO). Adds the cell and point arrays ColorAO (RGB, 0..255: colour by
          it with Map Scalars off) and ColorAOFloat, the cell array ColorPMI and the viewpoint
          array Color. Empty: no colour AO. An unreadable file is reported and the other arrays
          are still computed. A point array Color on the Viewpoint Importance input overrides the
          texture. Default empty: no colour AO.
        </Documentation>
      </StringVectorProperty>

      <IntVectorProperty name="TextureMapping"
                         command="SetTextureMapping"
                         number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Equirectangular"/>
          <Entry value="1" text="CubeMap"/>
        </EnumerationDomain>
        <Documentation>
          How the texture wraps the viewpoint sphere. Equirectangular (default): longitude along
          the width (-180 degrees at the left edge), latitude along the height (up at the top).
          CubeMap: a horizontal cross 4 faces wide and 3 high; middle row -B, +A, +B, -A, the up
          face above +A and the down face below it (with +Y up: -X +Z +X -Z, +Y on top).
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="TextureUpAxis"
                         command="SetTextureUpAxis"
                         number_of_elements="1"
                         default_values="4">
        <EnumerationDomain name="enum">
          <Entry value="0" text="+X"/>
          <Entry value="1" text="-X"/>
          <Entry value="2" text="+Y"/>
          <Entry value="3" text="-Y"/>
          <Entry value="4" text="+Z"/>
          <Entry value="5" text="-Z"/>
        </EnumerationDomain>
        <Documentation>
          The world axis that is up in the texture (its top row, or the top face of the cross).
          Default +Z.
        </Documentation>
      </IntVectorProperty>

      <!-- == Classic ambient occlusion (for comparison) == -->
      <IntVectorProperty name="ComputeClassicAO"
                         command="SetComputeClassicAO"
                         number_of_elements="1"
                         default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Also compute classic ambient occlusion for comparison: cell and point arrays ClassicAO
          in [0, 1] (1 = unoccluded), A = (1/pi) * integral over the hemisphere of V cos(theta),
          estimated with Embree rays from each cell centroid (stratified cosine-distributed
          directions with a fixed seed; two-sided: the more open hemisphere). Independent of the
          visibility backend. Default off.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ClassicAOSamples"
                         command="SetClassicAOSamples"
                         number_of_elements="1"
                         default_values="256">
        <IntRangeDomain name="range" min="1" max="65536" />
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="ComputeClassicAO" value="1" />
        </Hints>
        <Documentation>
          Rays per cell (per hemisphere) for ClassicAO, 1..65536, default 256. The error of the
          stratified estimate falls roughly like N^-3/4.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="ClassicAOMaxDistance"
                            command="SetClassicAOMaxDistance"
                            number_of_elements="1"
                            default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1e30" />
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="ComputeClassicAO" value="1" />
        </Hints>
        <Documentation>
          Maximum ray length for ClassicAO in the input's units: rays that hit nothing closer
          count as unoccluded (obscurances). 0 (default) = infinite; range 0..1e30.
        </Documentation>
      </DoubleVectorProperty>

      <!-- == Shading by the AO == -->
      <StringVectorProperty name="ShadeArray"
                            label="Shade Array"
                            command="SetInputArrayToProcess"
                            element_types="0 0 0 0 2"
                            number_of_elements="5"
                            default_values="0">
        <ArrayListDomain name="array_list"
                         attribute_type="Scalars"
                         none_string="None">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>
          Optional: a point or cell array of the input (for example a Temperature) to colour
          through the Shade Color Map and multiply by the point InformationAO, into the point
          array ShadedScalar (RGB, 0..255: colour by it with Map Scalars off). A cell array is
          first averaged to the points, weighted by the adjacent polygons' areas (as the
          filter's own point arrays); a vector array gives its magnitude. NaN values get the
          colour map's NaN colour. Default None: no ShadedScalar. A missing array is reported
          and the other arrays are still computed.
        </Documentation>
      </StringVectorProperty>

      <IntVectorProperty name="ShadeColorMap"
                         label="Shade Color Map"
                         command="SetShadeColorMap"
                         number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="CoolToWarm"/>
          <Entry value="1" text="Viridis"/>
          <Entry value="2" text="Inferno"/>
          <Entry value="3" text="Grayscale"/>
        </EnumerationDomain>
        <Documentation>
          The colour map of Shade Array: CoolToWarm (default; ParaView's preset Cool to Warm), Viridis,
          Inferno and Grayscale (NaN colours as in those presets: yellow, red, green, red).
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="UseShadeRange"
                         label="Use Shade Range"
                         command="SetUseShadeRange"
                         number_of_elements="1"
                         default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>
          Off (default): the colour map spans the finite range of Shade Array over the whole
          input. On: it spans Shade Range; values beyond it get the end colours.
        </Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="ShadeRange"
                            label="Shade Range"
                            command="SetShadeRange"
                            number_of_elements="2"
                            default_values="0 1">
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="UseShadeRange" value="1"/>
        </Hints>
        <Documentation>
          The values mapped to the two ends of the colour map when Use Shade Range is on:
          finite, lo below hi. Default 0 1.
        </Documentation>
      </DoubleVectorProperty>

      <StringVectorProperty name="ModelTextureFileName"
                            label="Model Texture"
                            command="SetModelTextureFileName"
                            number_of_elements="1"
                            default_values="">
        <FileListDomain name="files"/>
        <Hints>
          <FileChooser extensions="png jpg jpeg tif tiff bmp"
                       file_description="Model textures (PNG, JPEG, TIFF, BMP)"/>
          <AcceptAnyFile/>
        </Hints>
        <Documentation>
          The model's own texture (an image file) sampled at the points' texture coordinates
          (the input's active TCoords; u to the right, v up, bilinear, repeating) and multiplied
          by the point InformationAO, into the point array ShadedTexture (RGB, 0..255: colour
          by it with Map Scalars off). Default empty: none. A missing or unreadable file, or an
          input without texture coordinates, is reported and the other arrays are still
          computed.
        </Documentation>
      </StringVectorProperty>

      <PropertyGroup label="Viewpoints">
        <Property name="ViewpointSubdivision" />
        <Property name="DistanceFactor" />
        <Property name="Projection" />
        <Property name="ViewUp" />
      </PropertyGroup>
      <PropertyGroup label="Visibility">
        <Property name="Resolution" />
        <Property name="PixelWeighting" />
        <Property name="AreaEstimator" />
        <Property name="CullBackFaces" />
        <Property name="Backend" />
        <Property name="NumberOfThreads" />
        <Property name="VisibilityCacheSize" />
      </PropertyGroup>
      <PropertyGroup label="Interactive Tuning">
        <Property name="Preview" />
        <Property name="VisibilityReuseMemory" />
        <Property name="ReleaseVisibility" />
      </PropertyGroup>
      <PropertyGroup label="Viewpoint Importance">
        <Property name="ImportanceMode" />
        <Property name="NumberOfBestViews" />
        <Property name="ImportanceFloor" />
        <Property name="ViewSelectionThreshold" />
        <Property name="ComputeSaliency" />
        <Property name="ViewpointWeights" />
        <Property name="CustomViewpointPositionsAbsolute" />
        <Property name="ViewpointImportance" />
      </PropertyGroup>
      <PropertyGroup label="Ambient Occlusion">
        <Property name="NormalizationClip" />
        <Property name="EntropicIndex" />
      </PropertyGroup>

      <PropertyGroup label="Color Ambient Occlusion">
        <Property name="ColorTextureFileName"/>
        <Property name="TextureMapping"/>
        <Property name="TextureUpAxis"/>
      </PropertyGroup>

      <PropertyGroup label="Classic Ambient Occlusion">
        <Property name="ComputeClassicAO" />
        <Property name="ClassicAOSamples" />
        <Property name="ClassicAOMaxDistance" />
      </PropertyGroup>

      <PropertyGroup label="Shading by the AO">
        <Property name="ShadeArray"/>
        <Property name="ShadeColorMap"/>
        <Property name="UseShadeRange"/>
        <Property name="ShadeRange"/>
        <Property name="ModelTextureFileName"/>
      </PropertyGroup>

      <Hints>
        <ShowInMenu category="ITAO" />
        <!-- The mesh as a surface, coloured by its active point scalars,
             which the filter sets to InformationAO. -->
        <RepresentationType view="RenderView" type="Surface" port="0" />
        <!-- The viewpoints as points (coloured by VMI, the active scalars), so
             that the sphere around the mesh does not hide it when shown. -->
        <RepresentationType view="RenderView" type="Points" port="1" />
        <!-- ...but not shown after Apply (the eye in the Pipeline Browser, or
             Show(OutputPort(ao, 1), view), shows it): the camera frames the
             mesh, not a sphere three radii wide, and its VMI adds no second
             scalar bar. -->
        <View type="None" port="1" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
