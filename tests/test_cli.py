"""The ``houbolt-tables`` command line: help, info, verify, generate, and one-line
errors (no traceback) for missing or damaged files."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys

import h5py
import pytest

from houbolt_tables import schema

COMMAND = [sys.executable, "-m", "tablegen.cli"]


def run(args, env, **kwargs) -> subprocess.CompletedProcess:
    return subprocess.run(
        [*COMMAND, *map(str, args)], env=env, capture_output=True, text=True, **kwargs
    )


@pytest.mark.parametrize("command", ["generate", "info", "verify", "build-shipped"])
def test_help(command, repo_env):
    done = run([command, "--help"], repo_env)
    assert done.returncode == 0
    assert "usage: houbolt-tables" in done.stdout
    if command != "build-shipped":
        assert "examples:" in done.stdout


def test_info(ci_table_path, repo_env):
    done = run(["info", ci_table_path], repo_env)
    assert done.returncode == 0, done.stderr
    for words in (
        f"format          houbolt-kbar-table {schema.FORMAT_VERSION}",
        "table version",
        "domain x_bridge",
        "conventions",
        "checksums       ok",
        f"{ci_table_path.stat().st_size:,} bytes",
    ):
        assert words in done.stdout, words


@pytest.mark.parametrize("damage", ["missing", "junk", "truncated"])
def test_bad_file_is_one_line_error(ci_table_path, tmp_path, repo_env, damage):
    path = tmp_path / "table.h5"
    if damage == "junk":
        path.write_bytes(b"not a table")
    elif damage == "truncated":
        path.write_bytes(ci_table_path.read_bytes()[:100_000])
    for command in ("info", "verify"):
        done = run([command, path], repo_env)
        assert done.returncode == 2
        assert "Traceback" not in done.stderr
        lines = done.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("houbolt-tables: error:"), lines
        assert str(path) in lines[0]


def test_verify_passes_and_fails(ci_table_path, tmp_path, repo_env):
    done = run(["verify", ci_table_path, "--samples", "15"], repo_env)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "15 random points" in done.stdout and "15 bridge points" in done.stdout
    # A table claiming more accuracy than it has must fail verification.
    path = tmp_path / "overclaims.h5"
    shutil.copyfile(ci_table_path, path)
    with h5py.File(path, "r+") as f:
        attrs = schema.read_attrs(f)
        error = json.loads(attrs["interpolation_error"])
        attrs["interpolation_error"] = json.dumps({**error, "max": 1e-12, "bridge_max": 1e-12})
        attrs[schema.ATTRS_DIGEST] = schema.attrs_digest(attrs)
        schema.write_attrs(f, attrs)
    done = run(["verify", path, "--samples", "15"], repo_env)
    assert done.returncode == 1, done.stdout + done.stderr


def test_generate_named_spec(tmp_path, repo_env):
    out = tmp_path / "airfoil-ci.h5"
    done = run(["generate", "--spec", "airfoil-ci", "--out", out, "--jobs", "1"], repo_env)
    assert done.returncode == 0, done.stderr
    assert out.is_file() and not (tmp_path / "airfoil-ci.h5.tmp").exists()
    done = run(["generate", "--spec", tmp_path / "no-such-spec.json", "--out", out], repo_env)
    assert done.returncode == 2 and "Traceback" not in done.stderr
