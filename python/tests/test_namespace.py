"""`dir(grainpack)` is the public API: no helper modules, no private or imported names."""

from __future__ import annotations

import types

import grainpack

PUBLIC = {
    "DEFAULT_SCENARIO",
    "Distribution",
    "Domain",
    "GrainpackError",
    "Method",
    "Packing",
    "PackingError",
    "PackingInterrupted",
    "Scenario",
    "ScenarioError",
    "__version__",
    "cli",
    "measure",
    "pack",
    "report",
    "tiles",
    "toml_value",
}


def test_dir_shows_the_public_api_only():
    assert set(dir(grainpack)) == PUBLIC
    assert set(grainpack.__all__) == PUBLIC - {"cli", "tiles"}


def test_every_public_name_resolves():
    for name in PUBLIC:
        assert getattr(grainpack, name) is not None
    assert isinstance(grainpack.cli, types.ModuleType)
    assert callable(grainpack.cli.run)


def test_public_classes_belong_to_the_package():
    for name in ("Distribution", "Domain", "Method", "Scenario", "Packing", "GrainpackError", "ScenarioError"):
        assert getattr(grainpack, name).__module__ == "grainpack", name


def test_star_import_gives_the_public_api():
    namespace: dict = {}
    exec("from grainpack import *", namespace)
    namespace.pop("__builtins__")
    assert set(namespace) == PUBLIC - {"cli", "tiles"}


def test_the_compiled_module_has_no_command_line():
    from grainpack import _grainpack

    assert not hasattr(_grainpack, "cli_main")
