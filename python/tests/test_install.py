"""cmake --install puts the package where Python finds it: installed into a temporary prefix
from the build of $GRANUDIFF, imported from there (not from the source tree) by /usr/bin/python3,
it finds the installed binary P/bin/granudiff by itself."""
import os
import subprocess
import sys

import pytest


def test_installed_package_imports_and_finds_its_binary(binary, tmp_path):
    build = os.path.dirname(os.path.abspath(binary))
    if not os.path.isfile(os.path.join(build, "cmake_install.cmake")):
        pytest.skip("%s is not in a CMake build folder" % binary)
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", build, "--prefix", str(prefix)], check=True,
                   capture_output=True)
    site = prefix / "lib" / ("python%d.%d" % sys.version_info[:2]) / "dist-packages"
    assert (site / "granudiff" / "__init__.py").is_file()
    env = {"PATH": "/usr/bin:/bin", "PYTHONPATH": str(site), "PYTHONDONTWRITEBYTECODE": "1"}
    out = subprocess.run(["/usr/bin/python3", "-c",
                          "import granudiff; print(granudiff.__file__); "
                          "print(granudiff.find_binary()); "
                          "print(granudiff.plots._module().__file__)"],
                         cwd=tmp_path, env=env, capture_output=True, text=True, check=True)
    where, found, plots = out.stdout.split()
    assert where == str(site / "granudiff" / "__init__.py")
    assert found == str(prefix / "bin" / "granudiff")
    # The installed plots, not the source tree's.
    assert os.path.samefile(plots, prefix / "share" / "granudiff" / "plots" / "run.py")
