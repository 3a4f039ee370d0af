# SPDX-License-Identifier: BSD-3-Clause
"""The server-manager XML of the plugin against the VTK class.

* the proxy is "Information Ambient Occlusion" in the ITAO menu category;
* every member that vtkInformationAmbientOcclusion::PrintSelf reports is a
  property, with the class's default, a domain, and a <Documentation> that
  states the default; the expert ones are advanced; every property is in a
  property group;
* both output ports are declared, and the representation hints ask for a
  surface (port 0) and points (port 1), and no view for port 1 on Apply.
"""
import re

from paraview import servermanager as sm
from paraview.simple import *  # noqa: F401,F403

import itao_pvtest as t

args = t.parse_args()
t.load_plugin(args.plugin, globals())

pxm = sm.vtkSMProxyManager.GetProxyManager().GetActiveSessionProxyManager()
proxy = pxm.NewProxy("filters", "InformationAmbientOcclusion")
t.check(proxy is not None, "no proxy filters/InformationAmbientOcclusion")
t.check(proxy.GetXMLLabel() == "Information Ambient Occlusion",
        "label is %r" % proxy.GetXMLLabel())

hints = proxy.GetHints()
t.check(hints is not None, "no <Hints>")
menu = hints.FindNestedElementByName("ShowInMenu")
t.check(menu is not None and menu.GetAttribute("category") == "ITAO",
        "not in the ITAO menu category")
rep = {}
for i in range(hints.GetNumberOfNestedElements()):
    e = hints.GetNestedElement(i)
    if e.GetName() == "RepresentationType" and e.GetAttribute("view") == "RenderView":
        rep[int(e.GetAttribute("port"))] = e.GetAttribute("type")
t.check(rep == {0: "Surface", 1: "Points"}, "representation hints %r" % rep)
# Port 1 (the viewpoint sphere) is not shown on Apply: its preferred view is "None".
views = {int(e.GetAttribute("port")): e.GetAttribute("type")
         for e in (hints.GetNestedElement(i) for i in range(hints.GetNumberOfNestedElements()))
         if e.GetName() == "View"}
t.check(views == {1: "None"}, "view hints %r" % views)
t.check(proxy.GetNumberOfOutputPorts() == 2, "%d output ports" % proxy.GetNumberOfOutputPorts())
t.check([proxy.GetOutputPortName(i) for i in range(2)] == ["Mesh", "Viewpoints"],
        "output port names")


def printed_members(p):
    """The filter's own members as its PrintSelf prints them (after vtkAlgorithm's)."""
    printed = str(p.GetClientSideObject())
    printed = printed[printed.index("Progress Text:"):].splitlines()[1:]
    found = {}
    for line in printed:
        m = re.match(r"^  (\w+): (.*?)\s*$", line)  # own members: one indent level
        if m:
            found[m.group(1)] = m.group(2)
    return found


# The class's own defaults: the VTK object of a proxy whose properties were
# never pushed.
members = printed_members(proxy)
# Read-only results the class also prints (SetupTime, VisibilityTime, ...: the
# timing of the last run) are not properties.
members = {k: v for k, v in members.items() if not k.endswith("Time")}
probe = pxm.NewProxy("filters", "InformationAmbientOcclusion")
print("class members:", sorted(members))
t.check(len(members) >= 17, "PrintSelf reported only %r" % sorted(members))

# Properties of the proxy (beyond the inputs), by XML name.
names = []
commands = []  # buttons (a plain vtkSMProperty: a method call, no value)
it = proxy.NewPropertyIterator()
it.Begin()
while not it.IsAtEnd():
    prop = it.GetProperty()
    if prop.GetClassName() == "vtkSMProperty":
        commands.append(it.GetKey())
    elif not prop.IsA("vtkSMInputProperty") and not prop.GetInformationOnly():
        names.append(it.GetKey())
    it.Next()
t.check(commands == ["ReleaseVisibility"], "command properties %r" % commands)
t.check(sorted(names) == sorted(members),
        "XML properties %r differ from the class members %r" % (sorted(names), sorted(members)))

advanced_expected = {"DistanceFactor", "Projection", "PixelWeighting", "AreaEstimator", "NumberOfThreads",
                     "VisibilityCacheSize", "ImportanceFloor", "EntropicIndex", "ViewUp",
                     "ViewSelectionThreshold", "VisibilityReuseMemory", "ReleaseVisibility"}
grouped = set()
for g in range(proxy.GetNumberOfPropertyGroups()):
    group = proxy.GetPropertyGroup(g)
    for j in range(group.GetNumberOfProperties()):
        grouped.add(proxy.GetPropertyName(group.GetProperty(j)))

for name in commands:
    prop = proxy.GetProperty(name)
    t.check(prop.GetCommand() == name, "%s: command %r" % (name, prop.GetCommand()))
    proxy.InvokeCommand(name)  # the class's method (the interpreter reports a missing one)
    t.check(prop.GetDocumentation() is not None, "%s: no documentation" % name)
    t.check(prop.GetPanelVisibility() == "advanced", "%s: not advanced" % name)
    t.check(name in grouped, "%s is in no property group" % name)


def optional_array_default(name, prop):
    """For an optional input array (SetInputArrayToProcess with an
    ArrayListDomain, "None" by default: ShadeArray) the default as the
    documentation shows it; None for the other properties."""
    arrays = prop.FindDomain("vtkSMArrayListDomain")
    if arrays is None:
        return None
    none = arrays.GetNoneString()
    t.check(none == "None", "%s: the none choice is %r" % (name, none))
    t.check(prop.GetNumberOfElements() == 5 and prop.GetElement(4) in ("", none),
            "%s: the default array is %r" % (name, prop.GetElement(prop.GetNumberOfElements() - 1)))
    t.check(members[name] == "(none)", "%s: class default %r" % (name, members[name]))
    return none


def check_documentation_and_panel(name, prop, shown):
    doc = prop.GetDocumentation()
    text = " ".join(doc.GetDescription().split()) if doc else ""
    t.check(re.search(r"\bdefault\b", text, re.I) and re.search(r"(?<![\w+-])%s(?!\w)" % re.escape(shown), text, re.I),
            "%s: the documentation does not state the default %r" % (name, shown))
    advanced = prop.GetPanelVisibility() == "advanced"
    t.check(advanced == (name in advanced_expected),
            "%s: panel_visibility %r" % (name, prop.GetPanelVisibility()))
    t.check(name in grouped, "%s is in no property group" % name)
    print("ok %-22s %-26s default %-8r class %-12s %s" % (
        name, prop.GetClassName(), shown, members[name], "advanced" if advanced else ""))


for name in names:
    prop = proxy.GetProperty(name)
    cls = prop.GetClassName()
    if prop.GetRepeatCommand():
        # A repeatable list (ViewpointWeights): empty by default, no scalar default to compare.
        t.check(prop.GetNumberOfElements() == 0, "%s: a list, empty by default" % name)
        t.check(prop.GetDocumentation() is not None, "%s: no documentation" % name)
        continue
    shown = optional_array_default(name, prop)
    if shown is not None:
        check_documentation_and_panel(name, prop, shown)
        continue
    if prop.GetNumberOfElements() > 1:
        # A vector (ViewUp): every element against the class's "(x, y, z)"; no
        # range (the class refuses only zero and non-finite vectors).
        defaults = [prop.GetElement(k) for k in range(prop.GetNumberOfElements())]
        printed_values = [float(x) for x in members[name].strip("()").split(",")]
        t.check(printed_values == [float(x) for x in defaults],
                "%s: XML default %r, class default %r" % (name, defaults, members[name]))
        doc = prop.GetDocumentation()
        text = " ".join(doc.GetDescription().split()) if doc else ""
        shown = " ".join("%g" % x for x in defaults)
        t.check(re.search(r"\bdefault\b", text, re.I) and shown in text,
                "%s: the documentation does not state the default %r" % (name, shown))
        t.check((prop.GetPanelVisibility() == "advanced") == (name in advanced_expected),
                "%s: panel_visibility %r" % (name, prop.GetPanelVisibility()))
        t.check(name in grouped, "%s is in no property group" % name)
        print("ok %-22s %-26s default %-8r class %s" % (name, cls, defaults, members[name]))
        continue
    default = prop.GetElement(0)  # a fresh proxy holds the XML defaults
    printed_value = (members[name].split() or [""])[0]  # "512 MiB" -> "512"
    domain = None
    for kind in ("vtkSMEnumerationDomain", "vtkSMBooleanDomain", "vtkSMIntRangeDomain",
                 "vtkSMDoubleRangeDomain", "vtkSMFileListDomain"):
        domain = prop.FindDomain(kind)
        if domain is not None:
            break
    t.check(domain is not None, "%s has no domain" % name)
    if domain.IsA("vtkSMEnumerationDomain"):
        texts = {domain.GetEntryValue(k): domain.GetEntryText(k)
                 for k in range(domain.GetNumberOfEntries())}
        t.check(printed_value in (texts.get(default), str(default)),
                "%s: XML default %r (%r), class default %r"
                % (name, default, texts.get(default), printed_value))
    elif domain.IsA("vtkSMBooleanDomain"):
        t.check(printed_value == ("On" if default else "Off"),
                "%s: XML default %r, class default %r" % (name, default, printed_value))
    elif domain.IsA("vtkSMFileListDomain"):
        printed_value = members[name]  # a file name: may be empty
        t.check(printed_value in (default, "(none)", "\"%s\"" % default),
                "%s: XML default %r, class default %r" % (name, default, printed_value))
    else:
        t.check(float(printed_value) == float(default),
                "%s: XML default %r, class default %r" % (name, default, printed_value))
        t.check(domain.GetMinimumExists(0) and domain.GetMaximumExists(0),
                "%s: range domain without bounds" % name)
        lo, hi = domain.GetMinimum(0), domain.GetMaximum(0)
        t.check(lo <= float(default) <= hi, "%s: default outside [%g, %g]" % (name, lo, hi))
        # The domain's bounds are the class's clamp range: push values past
        # them to a second proxy's VTK object and read back what it kept.
        for beyond, bound in ((lo - 1, lo), (hi + 1, hi)):
            probe.GetProperty(name).SetElement(0, beyond)
            probe.UpdateVTKObjects()
            kept = printed_members(probe)[name].split()[0]
            t.check(float(kept) == float(bound), "%s: the class clamps %g to %s, the domain "
                    "says %g" % (name, beyond, kept, bound))
    doc = prop.GetDocumentation()
    text = " ".join(doc.GetDescription().split()) if doc else ""
    if domain.IsA("vtkSMEnumerationDomain"):
        shown = texts[default]
    elif domain.IsA("vtkSMBooleanDomain"):
        shown = "on" if default else "off"
    elif domain.IsA("vtkSMFileListDomain"):
        shown = default or "empty"
    else:
        shown = "%g" % default
    t.check(re.search(r"\bdefault\b", text, re.I) and re.search(r"(?<![\w+-])%s(?!\w)" % re.escape(shown), text, re.I),
            "%s: the documentation does not state the default %r" % (name, shown))
    advanced = prop.GetPanelVisibility() == "advanced"
    t.check(advanced == (name in advanced_expected),
            "%s: panel_visibility %r" % (name, prop.GetPanelVisibility()))
    t.check(name in grouped, "%s is in no property group" % name)
    print("ok %-22s %-26s default %-8r class %-12s %s" % (
        name, cls, default, members[name], "advanced" if advanced else ""))
print("TestPluginProxy: %d properties checked" % len(names))
