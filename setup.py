"""Builds the extension sges._sges with CMake (the target sges_python) for the interpreter running pip.

pip install --no-build-isolation .   (in a venv made with /usr/bin/python3 -m venv --system-site-packages)

Environment: SGES_CMAKE_ARGS adds CMake arguments (e.g. -DSGES_NATIVE=ON); SGES_BUILD_JOBS the build's -j
(default 2).
"""

import os
import pathlib
import shlex
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


class CMakeBuild(build_ext):
    """Configures and builds the library and the module with CMake, then copies the module into place."""

    def build_extension(self, ext):
        target = pathlib.Path(self.get_ext_fullpath(ext.name)).resolve()
        build = pathlib.Path(self.build_temp).resolve() / "cmake"
        package = build / "python"
        args = [
            "-S", str(ROOT), "-B", str(build),
            "-DCMAKE_BUILD_TYPE=Release",
            "-DSGES_BUILD_PYTHON=ON",
            "-DSGES_BUILD_TESTS=OFF", "-DSGES_BUILD_BENCHMARKS=OFF", "-DSGES_BUILD_EXAMPLES=OFF",
            "-DSGES_BUILD_APPS=OFF", "-DSGES_ENABLE_INSTALL=OFF", "-DSGES_WITH_MPI=OFF",
            "-DPython3_EXECUTABLE=" + sys.executable,
            "-DSGES_PYTHON_DIR=" + str(package),
        ] + shlex.split(os.environ.get("SGES_CMAKE_ARGS", ""))
        subprocess.run(["cmake"] + args, check=True)
        jobs = os.environ.get("SGES_BUILD_JOBS", "2")
        subprocess.run(["cmake", "--build", str(build), "--target", "sges_python", "-j", jobs], check=True)
        built = sorted((package / "sges").glob("_sges*.so"))
        if not built:
            raise RuntimeError("CMake built no sges/_sges*.so in %s" % package)
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[0], target)
        # The MuJoCo models travel with the package: sges.rl points SGES_MODEL_DIR at them if unset.
        models = target.parent / "models"
        models.mkdir(exist_ok=True)
        for xml in (ROOT / "models").glob("*.xml"):
            shutil.copyfile(xml, models / xml.name)


setup(ext_modules=[Extension("sges._sges", sources=[])], cmdclass={"build_ext": CMakeBuild})
