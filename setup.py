"""pip install . (docs/python.md): builds the forcenet package with CMake.

Offline, against Debian's setuptools and the libraries the build needs
(scripts/install-deps.sh):

    python3 -m pip install --no-build-isolation .

The extension is the CMake target forcenet_python, configured for the Python
that runs this file (so a venv's python gets a module for itself) with the
tests and programs switched off.
"""

import os
import pathlib
import re
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


def cmake_version():
    """The version, from the one place it is written: project(forcenet VERSION X.Y.Z)."""
    text = (ROOT / "CMakeLists.txt").read_text()
    found = re.search(r"project\(forcenet\s+VERSION\s+([0-9]+\.[0-9]+\.[0-9]+)", text)
    if not found:
        raise RuntimeError("forcenet: no project(forcenet VERSION X.Y.Z) in " + str(ROOT / "CMakeLists.txt"))
    return found.group(1)


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        target = pathlib.Path(self.get_ext_fullpath(ext.name)).resolve()
        build = pathlib.Path(self.build_temp).resolve() / "cmake"
        configure = ["cmake", "-S", str(ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                     "-DFORCENET_BUILD_TESTS=OFF", "-DFORCENET_BUILD_APPS=OFF", "-DFORCENET_BUILD_PYTHON=ON",
                     "-DPython3_EXECUTABLE=" + sys.executable]
        if shutil.which("ninja"):
            configure += ["-G", "Ninja"]
        if shutil.which("ccache"):
            configure += ["-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"]
        subprocess.check_call(configure)
        jobs = os.environ.get("FORCENET_BUILD_JOBS", "2")
        subprocess.check_call(["cmake", "--build", str(build), "--target", "forcenet_python", "-j", jobs])
        built = list((build / "python" / "forcenet").glob("_core*" + os.path.splitext(target.name)[1]))
        if len(built) != 1:
            raise RuntimeError("forcenet: the CMake build made no single _core module in " + str(build))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[0], target)


# setuptools' metadata folder goes under build/ (ignored by git), not beside
# setup.py where it would litter the clone.
(ROOT / "build").mkdir(exist_ok=True)

# name, licence and dependencies are in pyproject.toml's [project].
setup(
    version=cmake_version(),
    packages=["forcenet"],
    package_dir={"forcenet": "python/forcenet"},
    ext_modules=[CMakeExtension("forcenet._core")],
    cmdclass={"build_ext": CMakeBuild},
    zip_safe=False,
    options={"egg_info": {"egg_base": "build"}},
)
