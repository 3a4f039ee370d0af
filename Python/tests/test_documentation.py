"""Documentation/PythonAPI.md is the package's docstrings as they are now."""

import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_api_reference_is_up_to_date():
    subprocess.run([sys.executable, str(ROOT / "Python" / "make_api_reference.py"), "--check"], check=True)


def test_every_option_is_in_the_guide():
    import itao

    guide = (ROOT / "Documentation" / "Python.md").read_text(encoding="utf-8")
    missing = [o.python_name for o in itao.OPTIONS if f"`{o.python_name}`" not in guide]
    assert not missing, f"Documentation/Python.md does not describe {missing}"
