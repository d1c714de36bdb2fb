"""Shared fixtures: one small table (``TableSpec.ci()``), built once per test session."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from houbolt_tables import KernelTable, load_table
from houbolt_tables.lookup.integrity import CACHE_ENV

REPO = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="session", autouse=True)
def verdict_cache(tmp_path_factory) -> Path:
    """Table verdicts (:mod:`houbolt_tables.lookup.integrity`) of this session, kept apart
    from the user's cache; child processes inherit the setting."""
    folder = tmp_path_factory.mktemp("verdicts")
    os.environ[CACHE_ENV] = str(folder)
    return folder


@pytest.fixture(scope="session")
def repo_env(verdict_cache) -> dict[str, str]:
    """Environment for child processes (subprocesses, Dask workers) that import this
    checkout's packages, installed or not."""
    paths = [str(REPO), *filter(None, os.environ.get("PYTHONPATH", "").split(os.pathsep))]
    return {**os.environ, "PYTHONPATH": os.pathsep.join(paths)}


@pytest.fixture(scope="session")
def ci_spec():
    """The spec of the session's table."""
    from tablegen.strip.spec import TableSpec

    return TableSpec.ci()


@pytest.fixture(scope="session")
def ci_table_path(tmp_path_factory, ci_spec) -> Path:
    """``TableSpec.ci()`` built once (loky, 2 workers) into a session temporary folder.

    Tests must not modify this file: copy it first (see ``table_copy`` in the tests).
    """
    from tablegen.strip.generate import generate

    path = tmp_path_factory.mktemp("ci_table") / ci_spec.filename
    return generate(ci_spec, path, n_jobs=2, progress=False)


@pytest.fixture(scope="session")
def ci_table(ci_table_path) -> KernelTable:
    """The session's table, loaded."""
    return load_table(ci_table_path)


@pytest.fixture(scope="session")
def airfoil_ci_path(tmp_path_factory) -> Path:
    """``AirfoilTableSpec.ci()`` (the 2-D kernel) built once into a temporary folder."""
    from tablegen.airfoil.generate import generate
    from tablegen.airfoil.spec import AirfoilTableSpec

    spec = AirfoilTableSpec.ci()
    return generate(spec, tmp_path_factory.mktemp("airfoil_ci") / spec.filename, n_jobs=2)


@pytest.fixture(scope="session", params=["strip", "airfoil"])
def table_kind(request):
    """Each table kind in turn (``table_helpers.TableKind``): the session's small table of
    that kind with its opener, probe points and lookup, for the tests that hold for
    every kind (damaged files). ``indirect`` parametrization picks one kind."""
    from table_helpers import table_kind

    path = request.getfixturevalue(
        "ci_table_path" if request.param == "strip" else "airfoil_ci_path"
    )
    return table_kind(request.param, path)
