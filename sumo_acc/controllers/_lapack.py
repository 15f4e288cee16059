"""scipy's BLAS and LAPACK without importing the package ``scipy.linalg``.

Importing ``scipy.linalg`` (its array-API layer imports numpy.f2py and numpy.testing) was most
of an MPC episode's start-up (docs/cli.md, "Start-up"). The routines the
MPC's Newton solver calls live in extension modules of scipy that load alone in milliseconds:

- ``scipy.linalg._flapack``, the f2py wrappers that ``scipy.linalg.lapack`` re-exports (the
  same function objects): the numpy Newton step calls ``dpotrf``/``dpotrs`` from it
  (:func:`flapack`);
- ``scipy.linalg.cython_blas`` and ``cython_lapack``, whose Cython C-API capsules hold each
  routine's address: the numba kernels call those addresses (:func:`address`).

If scipy.linalg is loaded already, its own modules are used.
"""

from __future__ import annotations

import ctypes
import functools
import importlib.machinery
import importlib.util
import sys
from pathlib import Path
from types import ModuleType

_capsule_name = ctypes.pythonapi.PyCapsule_GetName
_capsule_name.restype, _capsule_name.argtypes = ctypes.c_char_p, [ctypes.py_object]
_capsule_pointer = ctypes.pythonapi.PyCapsule_GetPointer
_capsule_pointer.restype = ctypes.c_void_p
_capsule_pointer.argtypes = [ctypes.py_object, ctypes.c_char_p]


@functools.cache
def _linalg_extension(stem: str) -> ModuleType:
    """The extension module ``scipy.linalg.<stem>``, loaded without its package."""
    name = f"scipy.linalg.{stem}"
    if name in sys.modules:
        return sys.modules[name]
    scipy_spec = importlib.util.find_spec("scipy")  # finds, does not import, a top-level package
    folders = scipy_spec.submodule_search_locations if scipy_spec else None
    if not folders:
        raise ImportError(f"{name}: scipy is not installed")
    folder = Path(folders[0]) / "linalg"
    for suffix in importlib.machinery.EXTENSION_SUFFIXES:
        path = folder / f"{stem}{suffix}"
        spec = importlib.util.spec_from_file_location(name, path) if path.is_file() else None
        if spec is not None and spec.loader is not None:
            module = importlib.util.module_from_spec(spec)
            spec.loader.exec_module(module)
            return module
    raise ImportError(f"{name}: no extension module in {folder}")


def flapack() -> ModuleType:
    """``scipy.linalg._flapack``: the LAPACK wrappers ``scipy.linalg.lapack`` exports."""
    return _linalg_extension("_flapack")


def address(lib: str, name: str) -> int:
    """The address of the BLAS (``lib="blas"``) or LAPACK routine ``name`` of scipy's library.

    What ``numba.extending.get_cython_function_address`` returns for it, read from the
    capsule of ``scipy.linalg.cython_<lib>`` directly.
    """
    capsule = _linalg_extension(f"cython_{lib}").__pyx_capi__[name]
    pointer = _capsule_pointer(capsule, _capsule_name(capsule))
    if not pointer:
        raise ImportError(f"scipy.linalg.cython_{lib}: no address for {name}")
    return int(pointer)
