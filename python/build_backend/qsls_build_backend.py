"""The build backend of the `qsls` package: maturin, with MuJoCo found for the link.

The native module links MuJoCo 3.17.0 through mujoco-rs, which takes the library from the folder
named by `MUJOCO_DYNAMIC_LINK_DIR` (a `libmujoco.so` there). The library comes from the PyPI
wheel `mujoco==3.17.0`, a build requirement of this package (`pyproject.toml`): before handing
over to maturin, this backend links `libmujoco.so` to that wheel's `libmujoco.so.3.17.0` in a
temporary folder and points `MUJOCO_DYNAMIC_LINK_DIR` at it, unless the variable is already set.
At run time `import qsls` imports `mujoco` first, which loads the same library.
"""

import importlib.util
import os
import sys
import tempfile

from maturin import *  # noqa: F401,F403  (the PEP 517 hooks)
import maturin as _maturin

MUJOCO_SONAME = "libmujoco.so.3.17.0"

# maturin's hooks run the `maturin` program: find the one installed beside this Python even
# when its bin folder is not on PATH (`.venv/bin/python -m pip install --no-build-isolation`)
os.environ["PATH"] = os.path.dirname(sys.executable) + os.pathsep + os.environ.get("PATH", "")


def _point_at_mujoco():
    if os.environ.get("MUJOCO_DYNAMIC_LINK_DIR"):
        return
    spec = importlib.util.find_spec("mujoco")
    if spec is None or spec.origin is None:
        raise RuntimeError(
            "qsls: the build needs the PyPI package mujoco==3.17.0 (a build requirement in "
            "pyproject.toml) for libmujoco; it is not importable in the build environment"
        )
    library = os.path.join(os.path.dirname(spec.origin), MUJOCO_SONAME)
    if not os.path.exists(library):
        raise RuntimeError(f"qsls: {library} is missing: the mujoco wheel is not version 3.17.0")
    folder = tempfile.mkdtemp(prefix="qsls-mujoco-link-")
    os.symlink(library, os.path.join(folder, "libmujoco.so"))
    os.environ["MUJOCO_DYNAMIC_LINK_DIR"] = folder


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    _point_at_mujoco()
    return _maturin.build_wheel(wheel_directory, config_settings, metadata_directory)


def build_editable(wheel_directory, config_settings=None, metadata_directory=None):
    _point_at_mujoco()
    return _maturin.build_editable(wheel_directory, config_settings, metadata_directory)
