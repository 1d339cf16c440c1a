"""The package itself: stubs that cover the extension, a docstring with units on every
public function, the version, and `cmake --install` into site-packages."""
from __future__ import annotations

import ast
import inspect
import os
import pathlib
import shutil
import subprocess
import sys

import pytest

import gyronoise
from gyronoise import _gyronoise

PACKAGE_SOURCE = pathlib.Path(__file__).resolve().parents[1] / "gyronoise"


def test_the_stubs_declare_every_function_of_the_extension():
    tree = ast.parse((PACKAGE_SOURCE / "_gyronoise.pyi").read_text())
    declared = {node.name for node in tree.body if isinstance(node, (ast.FunctionDef, ast.ClassDef))}
    exported = {name for name in dir(_gyronoise) if not name.startswith("__")}
    assert exported == declared


@pytest.mark.parametrize("name", gyronoise.__all__)
def test_every_public_name_has_a_docstring(name):
    obj = getattr(gyronoise, name)
    if isinstance(obj, str):
        return
    assert inspect.getdoc(obj), name


@pytest.mark.parametrize("function, units", [
    (gyronoise.allan, ["Hz", " s", "rad/s", "deg/h"]),
    (gyronoise.fit, ["deg/sqrt(h)", "s)"]),
    (gyronoise.simulate, ["rad/s", " s."]),
    (gyronoise.validate, [" s"]),
])
def test_docstrings_state_units(function, units):
    doc = inspect.getdoc(function)
    for unit in units:
        assert unit in doc, (function.__name__, unit)


def test_version_is_the_project_s():
    assert gyronoise.__version__ == _gyronoise.__version__
    assert gyronoise.__version__.count(".") == 2


def test_cmake_install_puts_an_importable_package_in_site_packages(tmp_path):
    # The package's build directory is <build>/python/gyronoise; <build> is the CMake tree.
    build = pathlib.Path(gyronoise.__file__).resolve().parents[2]
    cmake = shutil.which("cmake")
    if cmake is None or not (build / "CMakeCache.txt").exists():
        pytest.skip("not run from a CMake build tree")
    cache = (build / "CMakeCache.txt").read_text()
    relative = next(line.split("=", 1)[1] for line in cache.splitlines()
                    if line.startswith("GYRONOISE_PYTHON_INSTALL_DIR:"))
    done = subprocess.run([cmake, "--install", str(build), "--prefix", str(tmp_path), "--component", "python"],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    site = tmp_path / relative
    assert (site / "gyronoise" / "__init__.py").exists()
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(site)
    probe = subprocess.run([sys.executable, "-c", "import gyronoise; print(gyronoise.__file__); "
                            "print(gyronoise.allan(range(100))['oadev'].m[0])"],
                           capture_output=True, text=True, env=env, cwd=tmp_path)
    assert probe.returncode == 0, probe.stderr
    assert probe.stdout.splitlines() == [str(site / "gyronoise" / "__init__.py"), "1"]
