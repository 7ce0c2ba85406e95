"""Where a result came from: software versions, device, git revision and the plugins a run used."""

from __future__ import annotations

import hashlib
import importlib
import inspect
import json
import platform
import subprocess
import sys
from functools import lru_cache
from pathlib import Path
from typing import Any

from shoetrib import __version__


@lru_cache(maxsize=1)
def git_revision() -> str:
    """The git revision of the shoetrib checkout, with '+dirty' for local changes, or 'unknown'."""
    here = Path(__file__).resolve().parent
    try:
        revision = subprocess.run(["git", "rev-parse", "HEAD"], cwd=here, capture_output=True,
                                  text=True, timeout=5, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=here,
                               capture_output=True, text=True, timeout=5).stdout.strip()
        return revision + ("+dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def warp_version() -> str:
    module = sys.modules.get("warp")
    return getattr(module, "__version__", None) or getattr(getattr(module, "config", None), "version", "not loaded") \
        if module else "not loaded"


MODEL_CODE_PACKAGES = ("shoetrib.kernels", "shoetrib.explicit", "shoetrib.micro", "shoetrib.solid3d", "shoetrib.meshing",
                       "shoetrib.multiscale", "shoetrib.wear")
"""First-party packages whose code computes results (kernels, solvers and what they share, meshing, multiscale,
wear)."""
MODEL_CODE_MODULES = ("shoetrib.contracts.material", "shoetrib.contracts.mechanism", "shoetrib.multiscale.friction_composition", "shoetrib.foundation.fits",
                      "shoetrib.foundation.units")


def _source_files(module_name: str) -> list[Path]:
    """The .py files of a module, or of every module of a package (its folder, recursively)."""
    try:
        module = importlib.import_module(module_name)
    except Exception:  # a plugin module that cannot be imported here still names itself in the hash
        return []
    file = getattr(module, "__file__", None)
    if not file:
        return []
    path = Path(file)
    if path.name == "__init__.py":
        return sorted(path.parent.rglob("*.py"))
    return [path]


@lru_cache(maxsize=64)
def _code_digest(module_names: tuple[str, ...]) -> str:
    digest = hashlib.sha256()
    files = sorted({f.resolve() for name in module_names for f in _source_files(name)})
    for name in module_names:
        digest.update(name.encode() + b"\0")
    for file in files:
        try:
            digest.update(file.name.encode() + b"\0" + file.read_bytes() + b"\0")
        except OSError:
            digest.update(file.name.encode() + b"\0unreadable\0")
    return digest.hexdigest()


def _defining_modules(record) -> list[str]:
    modules = []
    for attribute in ("execute", "factory", "expand", "summarize"):
        function = getattr(record, attribute, None)
        module = inspect.getmodule(function) if callable(function) else None
        if module is not None:
            modules.append(module.__name__)
    return modules


@lru_cache(maxsize=1)
def _distributions_of_packages() -> dict[str, list[str]]:
    import importlib.metadata

    return dict(importlib.metadata.packages_distributions())


def _distribution_of(plugin) -> tuple[str, str]:
    """(distribution, version) of a plugin's code, also when it was registered in-process by a script."""
    import importlib.metadata

    if not plugin.distribution.startswith("<"):
        return plugin.distribution, plugin.version
    top = plugin.module.split(".")[0]
    for name in _distributions_of_packages().get(top, []):
        try:
            return name, importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            continue
    return f"module {top}", "unversioned"


def model_version(registry, used: list) -> dict[str, Any]:
    """Which model computed a result: shoetrib's version, a SHA-256 of the source code that computes
    (kernels, solvers, and the modules of every plugin `used`), and the plugins' distribution versions.

    `used` holds RegisteredPlugin entries (as `registry.registered(kind, name)` returns them). Two
    results with the same model version came from the same code; a cache compares it before reuse.
    """
    modules = set(MODEL_CODE_PACKAGES) | set(MODEL_CODE_MODULES)
    distributions = {}
    for plugin in used:
        modules.add(plugin.module)
        modules.update(_defining_modules(plugin.record))
        name, version = _distribution_of(plugin)
        distributions[name] = version
    return {"shoetrib_version": __version__, "code_sha256": _code_digest(tuple(sorted(modules))),
            "distributions": dict(sorted(distributions.items()))}


def model_version_text(version: dict[str, Any] | None) -> str:
    """A short printable form: shoetrib 0.1.0, code 1a2b3c4d5e6f, plugins a 1.0, b 2.0."""
    if not version:
        return "unknown (stored before model versions were recorded)"
    plugins = ", ".join(f"{name} {v}" for name, v in version.get("distributions", {}).items())
    return f"shoetrib {version.get('shoetrib_version')}, code {str(version.get('code_sha256'))[:12]}" + \
        (f", plugins {plugins}" if plugins else "")


def provenance(*, device: str, plugins: list[dict[str, Any]], started_utc: str, finished_utc: str,
               wall_s: float, model: dict[str, Any] | None = None) -> dict[str, Any]:
    stored = {
        "shoetrib_version": __version__,
        "warp_version": str(warp_version()),
        "device": device,
        "git_revision": git_revision(),
        "plugins_json": json.dumps(plugins, sort_keys=True),
        "python": platform.python_version(),
        "platform": platform.platform(),
        "started_utc": started_utc,
        "finished_utc": finished_utc,
        "wall_s": float(wall_s),
    }
    if model is not None:
        stored["model_version_json"] = json.dumps(model, sort_keys=True)
    return stored
