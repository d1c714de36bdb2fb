"""Integrity of table files: the manifest of the shipped tables, and verdicts kept
so that each file version is checked whole once, not at every load.

A whole check hashes the file and compares it with its manifest entry (the
shipped tables: 0.05 s for the 62 MiB table), or, for a file the manifest does
not list, checks every data array against the checksum the file stores for it
(about 0.5 s for a table of that size). Its verdict is kept in a small JSON
cache, keyed on the file's resolved path, size, modification time and inode,
with the file's SHA-256: a file whose size, time or inode changed is checked
whole again. Verdicts are stored only for files last modified a while before
the check (as git treats "racily clean" files), so a file written and damaged
within one tick of the file system's clock is never taken for the file it
was. Between whole checks, reads stay guarded by HDF5's own checksums of every
chunk and header, and the small arrays and attributes are checked at every load.

The cache lives in ``$HOUBOLT_TABLES_CACHE`` if set, else in the user cache
folder (platformdirs); if it cannot be written, every load checks whole.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import time
from collections.abc import Callable
from pathlib import Path

from houbolt_tables.lookup.container import TableFormatError

__all__ = ["MANIFEST", "check", "file_sha256", "manifest_entry"]

MANIFEST = "MANIFEST.json"
CACHE_ENV = "HOUBOLT_TABLES_CACHE"
_VERDICTS = "verified.json"
#: A file modified less than this before its check gets no stored verdict.
_SETTLED_NS = 2_000_000_000


def file_sha256(path: Path) -> str:
    """SHA-256 of a file's bytes."""
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def manifest_entry(path: Path) -> dict | None:
    """The entry (``sha256``, ``size``) of ``path`` in the manifest of its folder, if any."""
    manifest = path.parent / MANIFEST
    if not manifest.is_file():
        return None
    return json.loads(manifest.read_text()).get("files", {}).get(path.name)


def check(path: Path, check_data: Callable[[Path], None] | None, *, verify: bool) -> None:
    """Refuse a damaged or replaced table file, checking it whole at most once per version.

    Parameters
    ----------
    path : Path
        An existing table file.
    check_data : callable or None
        Checks the data arrays the reader left unchecked against their stored
        checksums, raising :class:`TableFormatError` if one fails (the format's
        own check); None if the reader checks every array itself.
    verify : bool
        Also compare the file with its entry in the manifest beside it, if any.

    Raises
    ------
    TableFormatError
        If a data array fails its checksum, or (with ``verify``) the file's size or
        SHA-256 differ from its manifest entry.
    """
    stat = path.stat()
    key = str(path.resolve())
    stamp = [stat.st_size, stat.st_mtime_ns, stat.st_ino]
    verdicts = _read_verdicts()
    known = verdicts.get(key)
    trusted = isinstance(known, dict) and known.get("stamp") == stamp
    sha256 = known["sha256"] if trusted else None
    entry = manifest_entry(path) if verify else None
    if entry is not None:
        sha256 = sha256 or file_sha256(path)
        if stat.st_size != entry["size"] or sha256 != entry["sha256"]:
            raise TableFormatError(
                f"{path}: does not match its entry in {path.parent / MANIFEST} (size or "
                "sha256 differ): the file is damaged or was replaced; restore it "
                "(git checkout) or rebuild it with `make tables`"
            )
    if trusted:
        return
    # Bytes equal to the manifest's are those checked when the table was built; any
    # other file has its arrays checked against the checksums it stores.
    if check_data is not None and entry is None:
        check_data(path)
    if time.time_ns() - stat.st_mtime_ns > _SETTLED_NS:
        # Verdicts of files that are gone are dropped, so the cache stays small.
        verdicts = {k: v for k, v in verdicts.items() if Path(k).is_file()}
        verdicts[key] = {"stamp": stamp, "sha256": sha256 or file_sha256(path)}
        _write_verdicts(verdicts)


def _cache_file() -> Path:
    folder = os.environ.get(CACHE_ENV)
    if folder is None:
        import platformdirs  # only where the verdicts are stored

        folder = platformdirs.user_cache_dir("houbolt-tables")
    return Path(folder) / _VERDICTS


def _read_verdicts() -> dict:
    try:
        verdicts = json.loads(_cache_file().read_text())
    except (OSError, ValueError):  # none yet, unreadable or damaged: check whole
        return {}
    return verdicts if isinstance(verdicts, dict) else {}


def _write_verdicts(verdicts: dict) -> None:
    """Store the verdicts atomically; a cache that cannot be written is no error."""
    path = _cache_file()
    tmp = path.with_name(f"{path.name}.{os.getpid()}.tmp")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp.write_text(json.dumps(verdicts, indent=1, sort_keys=True))
        os.replace(tmp, path)
    except OSError:
        with contextlib.suppress(OSError):  # the folder itself may be what failed
            tmp.unlink(missing_ok=True)
