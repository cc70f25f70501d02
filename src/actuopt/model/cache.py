"""A disk cache of the derived leg models: the SymPy derivation takes about a second
per model and process, loading its CasADi functions a few milliseconds.

A model is stored under a key made of the derivation's own source (``model/leg.py``;
a floating base's, ``model/planar.py``, with the leg's that it borrows from), the CasADi
version, the joints (or legs), the convention and whether the ratios vary along the
stroke, so that any change to the physics derives afresh. The folder is
``$ACTUOPT_CACHE`` or ``$XDG_CACHE_HOME/actuopt``
(``~/.cache/actuopt``); ``ACTUOPT_CACHE=off`` turns the cache off. A cache that cannot be
read or written is ignored: the model is derived.
"""

from __future__ import annotations

import dataclasses
import hashlib
import os
import tempfile
from importlib import resources
from pathlib import Path

import casadi as ca


def cache_folder() -> Path | None:
    setting = os.environ.get("ACTUOPT_CACHE")
    if setting == "off":
        return None
    if setting:
        return Path(setting)
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "actuopt"


# The sources each kind of model is derived from.
SOURCES = {"leg": ("leg.py",), "planar": ("planar.py", "leg.py")}


def model_key(dof: int, convention: str, kind: str = "leg", varying: bool = False) -> str:
    files = resources.files("actuopt.model")
    source = b"".join(files.joinpath(name).read_bytes() for name in SOURCES[kind])
    digest = hashlib.sha256(source + ca.__version__.encode()).hexdigest()[:16]
    suffix = "-varying" if varying else ""
    return f"{kind}-{dof}dof-{convention}{suffix}-{digest}"


def load_model(model_class, dof: int, convention: str, varying: bool = False,
               kind: str = "leg", identity: dict | None = None):
    """The cached model, or None. ``identity``: the model's fields that are not
    functions (default: ``dof``, ``convention`` and ``varying``)."""
    folder = cache_folder()
    if folder is None:
        return None
    path = folder / model_key(dof, convention, kind, varying)
    functions = [f.name for f in dataclasses.fields(model_class) if f.type == "ca.Function"]
    try:
        loaded = {name: ca.Function.load(str(path / f"{name}.casadi")) for name in functions}
    except (OSError, RuntimeError):  # absent, partly written by another process, foreign
        return None
    if identity is None:
        identity = {"dof": dof, "convention": convention, "varying": varying}
    return model_class(**identity, **loaded)


def save_model(model, dof: int | None = None, convention: str | None = None,
               kind: str = "leg") -> None:
    """Store ``model`` (whole: written beside, then renamed into place); errors ignored."""
    folder = cache_folder()
    if folder is None:
        return
    dof = model.dof if dof is None else dof
    convention = model.convention if convention is None else convention
    target = folder / model_key(dof, convention, kind, getattr(model, "varying", False))
    try:
        folder.mkdir(parents=True, exist_ok=True)
        scratch = Path(tempfile.mkdtemp(dir=folder, prefix=".partial-"))
        for field in dataclasses.fields(model):
            if field.type == "ca.Function":
                getattr(model, field.name).save(str(scratch / f"{field.name}.casadi"))
        os.replace(scratch, target)
    except OSError:
        pass  # another process got there first, or the folder is read-only
