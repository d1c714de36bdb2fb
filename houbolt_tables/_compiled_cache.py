"""Where numba keeps the package's compiled code (``cache=True``).

In a checkout (source or editable install) it stays in ``__pycache__`` beside the
sources, numba's default, which git ignores. An installed package (a wheel in
site-packages, which may not be writable, and whose uninstall removes only the files it
installed) keeps it in the user's cache folder instead, ``houbolt-tables/numba`` there
(``$HOUBOLT_TABLES_CACHE/numba`` where that is set), unless ``NUMBA_CACHE_DIR`` says
otherwise. The compiled modules call :func:`configure` before their first function is
decorated; nothing here fails for want of a writable folder: numba then compiles
without caching.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import Any

from houbolt_tables import _data

__all__ = ["announce_compile", "configure", "folder", "without_notice"]

#: What has been announced in this process (one notice at most).
_ANNOUNCED: set[str] = set()


def folder() -> Path | None:
    """The folder for numba's cache, or None to leave numba's own choice (a checkout, or
    ``NUMBA_CACHE_DIR`` given)."""
    if os.environ.get("NUMBA_CACHE_DIR") or _data.checkout() is not None:
        return None
    base = os.environ.get("HOUBOLT_TABLES_CACHE")
    if base is None:
        import platformdirs

        base = platformdirs.user_cache_dir("houbolt-tables")
    return Path(base) / "numba"


def configure() -> None:
    """Point numba's cache at :func:`folder` (created if need be; left to numba where it
    cannot be)."""
    where = folder()
    if where is None:
        return
    try:
        where.mkdir(parents=True, exist_ok=True)
    except OSError:
        return  # numba falls back to its own user-wide folder, or compiles uncached
    import numba

    numba.config.CACHE_DIR = str(where)


def announce_compile(dispatcher: Any, what: str, seconds: int) -> None:
    """One line on stderr, the first time in a process that a compiled function has no
    cached code here: numba is about to compile ``what``, for about ``seconds``, once for
    this machine (a fresh install's first call, which would otherwise look hung).

    The test is numba's cache index for ``dispatcher``: absent means nothing was compiled
    for this source here yet (an index of an older source recompiles without a notice).
    """
    if _ANNOUNCED:
        return
    cache = getattr(dispatcher, "_cache", None)
    index = getattr(getattr(cache, "_cache_file", None), "_index_path", None)
    if index is None or os.path.exists(index):
        return
    _ANNOUNCED.add(what)
    print(
        f"houbolt-tables: compiling {what} for this machine, once (about {seconds} s; "
        "'houbolt-tables warm' does it ahead of time)",
        file=sys.stderr,
        flush=True,
    )


def without_notice() -> None:
    """No compile notice in this process: for ``houbolt-tables warm``, whose whole work it
    is (and which says so itself)."""
    _ANNOUNCED.add("warm")
