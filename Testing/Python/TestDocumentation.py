# SPDX-License-Identifier: BSD-3-Clause
"""The documentation's pictures come from Documentation/make_images.sh.

Every picture that README.md and Documentation/*.md show exists, is listed as
an output of the script ("# image: NAME" lines), and Documentation/images
holds nothing that the script does not make or that no page shows.

    python3 Testing/Python/TestDocumentation.py [--root SOURCE_DIR]
"""
import argparse
import glob
import os
import re
import sys


def shown_pictures(root):
    """{picture file name: [pages that show it]} over README.md and Documentation/*.md."""
    pages = [os.path.join(root, "README.md")] + sorted(
        glob.glob(os.path.join(root, "Documentation", "*.md")))
    shown = {}
    for page in pages:
        text = open(page, encoding="utf-8").read()
        for target in re.findall(r"!\[[^\]]*\]\(([^)\s]+)\)", text):
            path = os.path.normpath(os.path.join(os.path.dirname(page), target))
            shown.setdefault(path, []).append(os.path.relpath(page, root))
    return shown


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--root", default=os.path.normpath(os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "..")))
    root = p.parse_args().root
    images = os.path.join(root, "Documentation", "images")
    script = open(os.path.join(root, "Documentation", "make_images.sh"), encoding="utf-8").read()
    made = {os.path.join(images, n) for n in re.findall(r"^# image: (\S+)$", script, re.M)}
    shown = shown_pictures(root)
    present = set(glob.glob(os.path.join(images, "*")))
    failures = []
    for path, pages in sorted(shown.items()):
        if not os.path.isfile(path):
            failures.append("%s shows %s, which does not exist" % (", ".join(pages), path))
        elif path not in made:
            failures.append("%s (shown by %s) is not made by make_images.sh" % (path, ", ".join(pages)))
    for path in sorted(present - set(shown)):
        failures.append("%s is in Documentation/images but no page shows it" % path)
    for path in sorted(made - present):
        failures.append("make_images.sh lists %s, which is not in Documentation/images" % path)
    for f in failures:
        print("FAIL:", f)
    print("TestDocumentation: %d pictures shown, %d made by the script, %d problem(s)"
          % (len(shown), len(made), len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
