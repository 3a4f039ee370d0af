# SPDX-License-Identifier: BSD-3-Clause
"""The names the documentation cites exist: the filter's pvpython properties, and repository files.

The names come from README.md, Documentation/*.md and Documentation/examples/*.py:
* Python code (the example scripts and the ```python blocks of the Markdown), parsed with ast:
  the keyword arguments of InformationAmbientOcclusion(...) and every attribute of a variable
  bound to one, set or read (a set name must be a property; a read one may be any attribute of
  the proxy, PointData for example; called ones, methods such as UpdatePipeline, are left out);
* inline code that assigns an attribute, `filter.ViewpointWeights = [...]`;
* the first column of the user guide's table of properties ("property (pvpython name)");
* any inline-code mention of a server-manager XML name whose pvpython name differs (ParaView
  derives the pvpython name from the label: ColorTextureFileName is ColorTexture), which a
  reader would take for the pvpython name.
A name that is not on the proxy fails the test with the file and line that mention it. So does a
repository path the Markdown cites (a relative link, or inline text starting with Plugin/,
Filters/, Testing/, Documentation/, Data/, CMake/ or .ci/) that is neither in the tree nor
relative to the Markdown file's folder.
"""
import ast
import glob
import os
import re

from paraview.simple import *  # noqa: F401,F403

import itao_pvtest as t

args = t.parse_args()
t.load_plugin(args.plugin, globals())
root = os.path.dirname(os.path.abspath(args.data))  # the Data/ folder is at the top of the tree
ao = InformationAmbientOcclusion(Input=Sphere())  # noqa: F405
properties = set(ao.ListProperties())
xml_names = {ao.SMProxy.GetPropertyName(ao.GetProperty(p).SMProperty): p for p in properties}
renamed = {x: p for x, p in xml_names.items() if x != p}
print("pvpython properties:", sorted(properties))
print("XML names that are not the pvpython name:", renamed)

mentions = []  # (name, where, must be a property)


def python_mentions(source, where, first_line=1):
    """Properties named in Python code: keywords of InformationAmbientOcclusion(...) and
    attributes of the variables bound to such a call."""
    tree = ast.parse(source)
    filters = set()

    def is_filter_call(node):
        if not isinstance(node, ast.Call):
            return False
        f = node.func
        # itao.InformationAmbientOcclusion is the Python package's algorithm (Python.md),
        # whose keywords are the package's, not the proxy's.
        return (isinstance(f, ast.Name) and f.id == "InformationAmbientOcclusion") or \
            (isinstance(f, ast.Attribute) and f.attr == "InformationAmbientOcclusion"
             and not (isinstance(f.value, ast.Name) and f.value.id == "itao"))
    for node in ast.walk(tree):
        if is_filter_call(node):
            for kw in node.keywords:
                if kw.arg:
                    mentions.append((kw.arg, "%s:%d" % (where, first_line + node.lineno - 1), True))
        if isinstance(node, ast.Assign) and is_filter_call(node.value):
            filters.update(tg.id for tg in node.targets if isinstance(tg, ast.Name))
    called = {id(n.func) for n in ast.walk(tree) if isinstance(n, ast.Call)}
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) \
                and node.value.id in filters and id(node) not in called:
            mentions.append((node.attr, "%s:%d" % (where, first_line + node.lineno - 1),
                             isinstance(node.ctx, ast.Store)))
    return filters


docs = [os.path.join(root, "README.md")] + sorted(glob.glob(os.path.join(root, "Documentation", "*.md")))
examples = sorted(glob.glob(os.path.join(root, "Documentation", "examples", "*.py")))
t.check(len(docs) >= 5 and len(examples) >= 2, "documentation not found under %s" % root)
for path in examples:
    rel = os.path.relpath(path, root)
    found = python_mentions(open(path, encoding="utf-8").read(), rel)
    print("%s: filter variables %s" % (rel, sorted(found)))

table_rows = 0
for path in docs:
    rel = os.path.relpath(path, root)
    text = open(path, encoding="utf-8").read()
    lines = text.splitlines()
    # ```python blocks
    for m in re.finditer(r"^```python\n(.*?)^```", text, re.S | re.M):
        python_mentions(m.group(1), rel, text[:m.start(1)].count("\n") + 1)
    in_table, in_code = False, False
    for number, line in enumerate(lines, 1):
        where = "%s:%d" % (rel, number)
        if line.startswith("```"):
            in_code = not in_code
            continue
        if in_code:
            continue
        # the user guide's table of properties, by its header
        if re.match(r"^\|\s*property \(pvpython name\)", line):
            in_table = True
            continue
        if in_table:
            if not line.startswith("|"):
                in_table = False
            else:
                cell = line.split("|")[1].strip()
                m = re.match(r"^([A-Z]\w*)", cell)  # group rows start with **
                if m:
                    mentions.append((m.group(1), where, True))
                    table_rows += 1

# Repository paths cited by the Markdown.
paths, absent = 0, []
for path in docs:
    rel = os.path.relpath(path, root)
    for number, line in enumerate(open(path, encoding="utf-8"), 1):
        cited = re.findall(r"\]\(([^)#\s]+)", line) + re.findall(
            r"(?<![\w/.-])((?:Plugin|Filters|Testing|Documentation|Data|CMake|\.ci)/[\w./+-]*[\w/])", line)
        for c in cited:
            if re.match(r"^[a-z]+:", c):
                continue  # a URL
            paths += 1
            if not (os.path.exists(os.path.join(os.path.dirname(path), c))
                    or os.path.exists(os.path.join(root, c))):
                absent.append("%s:%d: %s does not exist" % (rel, number, c))
for a in absent:
    print("FAIL", a)
t.check(paths >= 20, "only %d cited paths found" % paths)
print("%d cited repository paths, %d absent" % (paths, len(absent)))

# Inline code, also where a span runs over a line break; fenced blocks blanked out.
for path in docs:
    rel = os.path.relpath(path, root)
    text = re.sub(r"^```.*?^```", lambda m: re.sub(r"[^\n]", " ", m.group(0)),
                  open(path, encoding="utf-8").read(), flags=re.S | re.M)
    for m in re.finditer(r"`([^`]+)`", text):
        code, where = " ".join(m.group(1).split()), "%s:%d" % (rel, text[:m.start()].count("\n") + 1)
        assigned = re.match(r"^\w+\.([A-Z]\w*)\s*=", code)
        if assigned:
            mentions.append((assigned.group(1), where, True))
        if code in renamed:
            mentions.append((code, where, True))

t.check(table_rows >= 20, "the user guide's table of properties has %d rows" % table_rows)
t.check(len(mentions) >= 40, "only %d mentions found" % len(mentions))
missing = []
for name, where, must_be_property in mentions:
    ok = name in properties if must_be_property else (name in properties or hasattr(ao, name))
    if not ok:
        hint = " (the pvpython name is %s)" % renamed[name] if name in renamed else ""
        missing.append("%s: %s is not a property of the proxy%s" % (where, name, hint))
for m in missing:
    print("FAIL", m)
t.check(not missing and not absent, "%d documented names are not on the proxy, %d cited files do "
        "not exist:\n  %s" % (len(missing), len(absent), "\n  ".join(missing + absent)))
print("TestDocumentedNames: %d mentions of %d names checked (%d table rows)"
      % (len(mentions), len({m[0] for m in mentions}), table_rows))
