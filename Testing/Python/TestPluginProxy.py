# SPDX-License-Identifier: BSD-3-Clause
"""The server-manager XML of the plugin against the VTK class.

* the proxy is "Information Ambient Occlusion" in the ITAO menu category;
* every member that vtkInformationAmbientOcclusion::PrintSelf reports is a
  property, with the class's default, a domain, and a <Documentation> that
  states the default; the expert ones are advanced; every property is in a
  property group;
* both output ports are declared, and the representation hints ask for a
  surface (port 0) and points (port 1), and no view for port 1 on Apply;
* the option table (Filters/Core/Channel/itaoOptionTable.h), as `itao --list-options`
  prints it, agrees with the XML (defaults, range domains, enumeration
  entries), with the class (Get<Name>MinValue/MaxValue, defaults) and with
  itao's parser (a value past a range is refused with that range, an unknown
  choice with every keyword).
"""
import os
import re
import subprocess
import sys

from paraview import servermanager as sm
from paraview.simple import *  # noqa: F401,F403

import itao_pvtest as t


def take_itao_argument():
    """--itao PATH (the itao program) out of sys.argv, before itao_pvtest reads it."""
    i = sys.argv.index("--itao")
    path = sys.argv[i + 1]
    del sys.argv[i:i + 2]
    return path


itao = take_itao_argument()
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


def option_table():
    """{name: spec} from `itao --list-options` (one tab-separated line per option)."""
    out = subprocess.run([itao, "--list-options"], check=True, stdout=subprocess.PIPE,
                         universal_newlines=True).stdout
    specs = {}
    for line in out.splitlines():
        f = line.split("\t")
        t.check(len(f) == 9 and f[0] == "option", "--list-options line %r" % line)
        choices = [] if f[7] == "-" else [c.split("=", 1) for c in f[7].split(",")]
        specs[f[1]] = dict(flag=None if f[2] == "-" else f[2], type=f[3], default=float(f[4]),
                           min=float(f[5]), max=float(f[6]), choices=choices,
                           filter=f[8] == "filter")
    return specs


specs = option_table()
# The class's defaults as its PrintSelf shows them (a proxy whose properties were never pushed).
class_defaults = printed_members(pxm.NewProxy("filters", "InformationAmbientOcclusion"))
clamp_probe = pxm.NewProxy("filters", "InformationAmbientOcclusion")
# Every scalar property is in the table; the others are vectors, lists, files and the array.
not_in_table = {"ViewUp", "ViewpointWeights", "ColorTextureFileName", "ModelTextureFileName",
                "ShadeArray", "ShadeRange"}
table_names = {n for n, spec in specs.items() if spec["filter"]}
t.check(table_names == set(names) - not_in_table,
        "option table %r, XML properties %r" % (sorted(table_names), sorted(set(names) - not_in_table)))


def printed_number(text, spec):
    """A value as PrintSelf prints it ("512 MiB", "On", "Orthographic", "0 (infinite)") as a number."""
    word = (text.split() or [""])[0]
    if spec["type"] == "boolean":
        return {"On": 1.0, "Off": 0.0}.get(word)
    names = [c[0] for c in spec["choices"]]
    return float(names.index(word)) if word in names else float(word)


def check_option_against_xml(name, spec):
    prop = proxy.GetProperty(name)
    t.check(float(prop.GetElement(0)) == spec["default"],
            "%s: XML default %r, table %r" % (name, prop.GetElement(0), spec["default"]))
    if spec["type"] == "boolean":
        t.check(prop.FindDomain("vtkSMBooleanDomain") is not None, "%s: no boolean domain" % name)
    elif spec["type"] == "choice":
        domain = prop.FindDomain("vtkSMEnumerationDomain")
        t.check(domain is not None, "%s: no enumeration domain" % name)
        entries = [(domain.GetEntryValue(k), domain.GetEntryText(k)) for k in range(domain.GetNumberOfEntries())]
        t.check(entries == [(k, c[0]) for k, c in enumerate(spec["choices"])],
                "%s: XML entries %r, table %r" % (name, entries, spec["choices"]))
    else:
        domain = prop.FindDomain("vtkSMIntRangeDomain" if spec["type"] == "integer" else "vtkSMDoubleRangeDomain")
        t.check(domain is not None, "%s: no %s range domain" % (name, spec["type"]))
        t.check((domain.GetMinimum(0), domain.GetMaximum(0)) == (spec["min"], spec["max"]),
                "%s: XML range %g..%g, table %g..%g" % (name, domain.GetMinimum(0), domain.GetMaximum(0),
                                                      spec["min"], spec["max"]))


def check_option_against_class(name, spec):
    got = printed_number(class_defaults[name], spec)
    t.check(got == spec["default"], "%s: class default %r, table %r" % (name, class_defaults[name], spec["default"]))
    if spec["type"] == "boolean":
        return
    # The class clamps to the table's range: values past it, pushed, read back as its ends.
    for beyond, bound in ((spec["min"] - 1, spec["min"]), (spec["max"] + 1, spec["max"])):
        clamp_probe.GetProperty(name).SetElement(0, beyond if spec["type"] == "real" else int(beyond))
        clamp_probe.UpdateVTKObjects()
        kept = printed_number(printed_members(clamp_probe)[name], spec)
        t.check(kept == bound, "%s: the class clamps %g to %r, the table says %g" % (name, beyond, kept, bound))


def run_itao(option, value):
    cup = os.path.join(args.data, "cup.obj")
    out = os.path.join(args.output, "option-table.vtp")
    p = subprocess.run([itao, cup, "-o", out, option, value], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, universal_newlines=True)
    t.check(not os.path.exists(out), "%s %s wrote an output" % (option, value))
    return p.returncode, p.stderr


def check_option_against_cli(name, spec):
    if spec["type"] in ("integer", "real"):
        beyond = spec["max"] * 10 if spec["max"] > 1e6 else spec["max"] + 1
        rc, err = run_itao(spec["flag"], "%.17g" % beyond)
        expected = "%s needs %s in %g..%g" % (spec["flag"], "an integer" if spec["type"] == "integer"
                                              else "a number", spec["min"], spec["max"])
        t.check(rc == 2 and expected in err, "%s %g: exit %d, %r (expected %r)"
                % (spec["flag"], beyond, rc, err, expected))
    elif spec["type"] == "choice":
        rc, err = run_itao(spec["flag"], "no-such-choice")
        t.check(rc == 2 and all(c[1] in err for c in spec["choices"]),
                "%s: exit %d, %r does not list %r" % (spec["flag"], rc, err, spec["choices"]))


os.makedirs(args.output, exist_ok=True)
for name, spec in sorted(specs.items()):
    if spec["filter"]:
        check_option_against_xml(name, spec)
        check_option_against_class(name, spec)
    if spec["flag"] and spec["type"] != "boolean":
        check_option_against_cli(name, spec)
    print("ok option %-32s %-8s default %-6g %s" % (name, spec["type"], spec["default"], spec["flag"] or ""))
print("TestPluginProxy: %d properties checked, %d options of the table" % (len(names), len(specs)))
