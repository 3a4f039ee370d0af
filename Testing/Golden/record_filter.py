"""The filter's outputs through pvpython (called by record.sh)."""
import os
from paraview.simple import *  # noqa: F401,F403 (the plugin's filter joins this namespace)

LoadPlugin(os.environ["ITAO_PLUGIN"], ns=globals())
out = os.environ["ITAO_GOLDEN_OUT"]
data = os.environ["ITAO_DATA"]


def ITAO(source, **options):
    """The filter on `source`, made while `source` is the active source:
    paraview.simple takes array defaults from the active source, not Input."""
    SetActiveSource(source)
    return InformationAmbientOcclusion(Input=source, **options)


def save(name, f):
    f.UpdatePipeline()
    SaveData(os.path.join(out, "filter-%s.vtp" % name), proxy=f, DataMode="Ascii")
    SaveData(os.path.join(out, "filter-%s-views.vtp" % name), proxy=OutputPort(f, 1),
             DataMode="Ascii")


def OutputPort(f, i):
    from paraview.servermanager import OutputPort as Port
    return Port(f, i)


bunny = OpenDataFile(os.path.join(data, "bunny.obj"))
save("bunny-embree", ITAO(bunny, Backend="Embree"))
save("bunny-osmesa", ITAO(bunny, Backend="OSMesa",
                                                 ViewpointSubdivision=1))
cup = OpenDataFile(os.path.join(data, "cup.obj"))
save("cup-best", ITAO(
    cup, Backend="Embree", ImportanceMode="BestViews", NumberOfBestViews=2,
    ComputeSaliency=1, ComputeClassicAO=1, ClassicAOSamples=32, EntropicIndex=0.5,
    ViewpointSubdivision=2))
sphere = Sphere(ThetaResolution=24, PhiResolution=12)
save("sphere-crosscheck", ITAO(sphere, Backend="CrossCheck",
                                                      ViewpointSubdivision=1, Preview=0))
save("sphere-preview", ITAO(sphere, Backend="Embree", Preview=1))
