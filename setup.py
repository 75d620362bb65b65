"""Builds the voxprm Python package: the pure-Python files of python/voxprm/ and the _voxprm
extension, which CMake compiles (python/CMakeLists.txt) together with the static layer
libraries it links. pyproject.toml has the metadata; `pip install .` runs this.

The CMake build needs what a source build of voxprm needs (scripts/setup.sh installs it):
CMake, a C++20 compiler, pybind11, Python's development files and the libraries the layers use.
It lives in build-pip/ (so that a second install only rebuilds what changed). Environment:
  CMAKE_ARGS                   more CMake options, e.g. -DCMAKE_CXX_COMPILER_LAUNCHER=ccache
  CMAKE_BUILD_PARALLEL_LEVEL   compile jobs (default: the CPU count)
"""
import os
import pathlib
import re
import shlex
import shutil
import subprocess
import sys
import sysconfig

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


def cmake_project_version():
    text = (ROOT / "CMakeLists.txt").read_text()
    match = re.search(r"project\(voxprm\s+VERSION\s+([0-9.]+)", text)
    if not match:
        sys.exit("setup.py: no 'project(voxprm VERSION x.y.z' in CMakeLists.txt")
    return match.group(1)


class CMakeExtension(Extension):
    """An extension that CMake builds: no sources of its own here."""

    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        cmake = shutil.which("cmake")
        if cmake is None:
            sys.exit("setup.py: cmake not found (Debian: apt-get install cmake, or run "
                     "scripts/setup.sh)")
        build = pathlib.Path(self.build_temp).resolve() / "cmake"
        configure = [
            cmake, "-S", str(ROOT), "-B", str(build),
            "-DCMAKE_BUILD_TYPE=" + ("Debug" if self.debug else "Release"),
            # The extension is built for the interpreter that runs pip.
            "-DPython3_EXECUTABLE=" + sys.executable,
            # Static layers linked into the extension: one self-contained shared object.
            "-DBUILD_SHARED_LIBS=OFF",
            "-DVOXPRM_BUILD_PYTHON=ON",
            "-DVOXPRM_BUILD_TESTS=OFF", "-DVOXPRM_BUILD_BENCH=OFF",
            "-DVOXPRM_WITH_OMPL=OFF", "-DVOXPRM_WITH_VIEWER=OFF",
        ]
        if shutil.which("ninja") and not (build / "CMakeCache.txt").exists():
            configure += ["-G", "Ninja"]
        configure += shlex.split(os.environ.get("CMAKE_ARGS", ""))
        subprocess.run(configure, check=True)
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL") or str(os.cpu_count() or 1)
        subprocess.run([cmake, "--build", str(build), "--target", "_voxprm", "--parallel", jobs],
                       check=True)

        suffix = sysconfig.get_config_var("EXT_SUFFIX")
        built = build / "python" / "voxprm" / ("_voxprm" + suffix)
        if not built.exists():
            sys.exit(f"setup.py: CMake did not build {built} (is pybind11 installed? Debian: "
                     "apt-get install pybind11-dev python3-dev)")
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(built, target)


setup(
    version=cmake_project_version(),
    ext_modules=[CMakeExtension("voxprm._voxprm")],
    cmdclass={"build_ext": CMakeBuild},
    # Not build/: that is the CMake build folder of scripts/setup.sh.
    options={"build": {"build_base": "build-pip"}},
)
