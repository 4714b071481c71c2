"""Where granmd's own files are, whether the package runs from the source tree or is installed.

- From the source tree (python/granmd/ of a checkout): the presets and configs are the
  checkout's configs/, the binary is build/granmd.
- Installed (`cmake --install`): _installed.py, written by the install rule, names the share
  directory (configs/ and configs/presets/) and the binary.
GRANMD_DATA_DIR (a directory holding configs/) and GRANMD_BINARY override both.
"""
from __future__ import annotations

import os
import shutil
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent

try:  # present only in an installed package
    from . import _installed  # type: ignore[attr-defined]
except ImportError:  # running from the source tree
    _installed = None


def source_tree():
    """The checkout this package lies in, or None when it is installed."""
    root = PACKAGE.parent.parent
    if (root / "CMakeLists.txt").is_file() and (root / "configs" / "presets").is_dir():
        return root
    return None


def data_dir():
    """The directory holding configs/ (and configs/presets/)."""
    env = os.environ.get("GRANMD_DATA_DIR")
    if env:
        return Path(env)
    root = source_tree()
    if root is not None:
        return root
    if _installed is not None:
        return Path(_installed.DATA_DIR)
    raise RuntimeError("granmd: cannot find configs/: set GRANMD_DATA_DIR to the directory that holds it")


def presets_dir():
    return data_dir() / "configs" / "presets"


def binary_candidates():
    """Where the granmd program may be, most specific first (None entries are skipped)."""
    root = source_tree()
    return [os.environ.get("GRANMD_BINARY"),
            str(root / "build" / "granmd") if root else None,
            getattr(_installed, "BINARY", None),
            shutil.which("granmd")]
