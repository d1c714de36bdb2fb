"""Rebuilding the shipped tables and checking them against the shipped files
(what ``make tables`` runs, through ``houbolt-tables build-shipped``).

Each shipped spec is built into ``tables/.build/`` and compared with the file
in ``tables/`` value by value (:mod:`tablegen.compare`). The shipped files and
``MANIFEST.json`` are the committed reference and are never overwritten: a
rebuild that agrees to the stored precision is discarded, one that differs
beyond it is kept in ``tables/.build/`` for inspection and reported. A table
the manifest does not list yet (a new version being added) is installed and
listed.
"""

from __future__ import annotations

import json
import logging
import os
import shutil
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from houbolt_tables.lookup.integrity import MANIFEST, file_sha256
from tablegen.compare import compare_tables

log = logging.getLogger("houbolt-tables")

BUILD = ".build"


@dataclass(frozen=True)
class Outcome:
    """What became of one shipped table."""

    name: str
    ok: bool
    verdict: str
    identical: bool = False


def build_shipped(
    folder: str | Path, specs: Sequence, build: Callable[[object, Path], Path]
) -> tuple[int, str]:
    """Rebuild ``specs`` and check each against its shipped file in ``folder``.

    Parameters
    ----------
    folder : str or Path
        The folder of the shipped tables and their ``MANIFEST.json``.
    specs : sequence
        The shipped specs (each with a ``filename``).
    build : callable
        ``build(spec, path) -> path``: builds one table file.

    Returns
    -------
    status : int
        0 if every rebuild agrees with its shipped file (or was added), 1 otherwise.
    summary : str
        One line: what was built, how long it took, the verdict.
    """
    folder = Path(folder)
    work = folder / BUILD
    work.mkdir(parents=True, exist_ok=True)
    manifest_path = folder / MANIFEST
    manifest = json.loads(manifest_path.read_text()) if manifest_path.is_file() else {"files": {}}
    start = time.monotonic()
    outcomes = []
    for spec in specs:
        built = build(spec, work / spec.filename)
        outcome = _check(folder, built, manifest["files"])
        (log.info if outcome.ok else log.error)("%s: %s", folder / spec.filename, outcome.verdict)
        outcomes.append(outcome)
    manifest_path.write_text(json.dumps(manifest, indent=2, sort_keys=True) + "\n")
    ok = all(o.ok for o in outcomes)
    if ok:
        shutil.rmtree(work, ignore_errors=True)
    return (0 if ok else 1), _summary(outcomes, time.monotonic() - start, work)


def _check(folder: Path, built: Path, files: dict) -> Outcome:
    """Compare one rebuilt file with its shipped copy; install it only if it is new."""
    name = built.name
    target = folder / name
    known = files.get(name)
    entry = {"sha256": file_sha256(built), "size": built.stat().st_size}
    if known is None:
        os.replace(built, target)
        files[name] = entry
        return Outcome(name, True, f"new table, added to {MANIFEST}")
    if not target.is_file():
        if entry == known:
            os.replace(built, target)
            return Outcome(name, True, "identical bytes (the missing file is restored)", True)
        return Outcome(
            name,
            False,
            "there is no shipped file to compare with and the rebuild's bytes differ from "
            f"{MANIFEST}: restore the shipped file (git checkout {target}) and run "
            "`make tables` again",
        )
    if file_sha256(target) != known["sha256"] or target.stat().st_size != known["size"]:
        return Outcome(
            name,
            False,
            f"the shipped file differs from its entry in {MANIFEST} (damaged or replaced): "
            f"restore it (git checkout {target}) and run `make tables` again",
        )
    comparison = compare_tables(target, built)
    if comparison.agrees:
        built.unlink()
        return Outcome(name, True, comparison.verdict, comparison.identical)
    return Outcome(
        name,
        False,
        f"the rebuild differs from the shipped table beyond rounding: {comparison.verdict}. "
        f"Nothing was overwritten; the rebuild is kept at {built}. The generator's numerics "
        "or this machine's numerical libraries changed the values: compare the two files "
        "(`houbolt-tables info`) and report it with your numpy and scipy versions",
    )


def _summary(outcomes: list[Outcome], seconds: float, work: Path) -> str:
    minutes, rest = divmod(round(seconds), 60)
    took = f"{minutes} min {rest:02d} s" if minutes else f"{rest} s"
    names = ", ".join(o.name for o in outcomes)
    if not all(o.ok for o in outcomes):
        failed = ", ".join(o.name for o in outcomes if not o.ok)
        return f"tables: rebuilt {names} in {took}: FAILED for {failed} (see above; kept in {work})"
    if all(o.identical for o in outcomes):
        verdict = "identical bytes to the shipped files"
    else:
        verdict = "; ".join(f"{o.name}: {o.verdict}" for o in outcomes)
        verdict += "; the shipped files are kept"
    return f"tables: rebuilt {names} in {took}: {verdict}"
