"""The ``houbolt-tables`` command: every subcommand, in the runtime.

``info``, ``warm`` and ``docs`` are the runtime's; ``flutter``, ``trim`` and ``qhh`` run a
Nastran deck (:mod:`houbolt_tables.interop.nastran`, the ``[nastran]`` extra); ``generate``,
``verify`` and ``build-shipped`` are the generator's (:mod:`tablegen.cli`, the
``[generate]`` extra), imported only when one of them runs. Each error is one line,
``houbolt-tables: error: ...``, with exit status 2.
"""

from __future__ import annotations

import argparse
import sys
import time

from houbolt_tables import _data

__all__ = ["main"]

#: The generator's subcommands (tablegen.cli parses their arguments): name -> help.
GENERATOR = {
    "generate": "build a table (resumable; the [generate] extra)",
    "verify": "check a table against the direct kernel (the [generate] extra)",
    "build-shipped": "rebuild the shipped tables and compare them with the shipped files",
}
#: Subcommands on Nastran decks (houbolt_tables.interop.nastran parses their arguments).
NASTRAN = {
    "flutter": "run a Nastran deck's FLUTTER cases with this package's aerodynamics "
    "(flutter DECK.bdf [--op2 F | --modes F | --solve] [--case SID] [--out DIR])",
    "trim": "trim a Nastran deck's SOL 144 subcases with this package's steady aerodynamics "
    "(trim DECK.bdf [--op2 F | --modes F] [--subcase N] [--out DIR])",
    "qhh": "write Q over a Nastran deck's MKAERO list (qhh DECK.bdf [--op2 F | --modes F | "
    "--solve] --out Q.op4 or Q.h5)",
}


def _cmd_info(args: argparse.Namespace) -> int:
    from houbolt_tables import load_table
    from houbolt_tables.lookup.shipped import open_table

    table = load_table() if args.path is None else open_table(args.path)
    attrs = table.attrs
    print(f"file            {table.source} ({table.source.stat().st_size:,} bytes)")
    print(f"format          {attrs['format']} {attrs['format_version']}")
    print(f"table version   {table.version}")
    print(f"conventions     {attrs['conventions']}")
    # As in the code: `tabulated` the file's own bounds, `domain` how far lookups reach
    # (beyond the tabulated bounds, by the exact kernel).
    tabulated = table.tabulated
    for axis, (lo, hi) in tabulated.items():
        print(f"tabulated {axis:<5} [{lo:g}, {hi:g}]")
    if tabulated != table.domain:
        reach = ", ".join(
            f"{axis} [{lo:g}, {hi:g}]" for axis, (lo, hi) in table.domain.items()
            if (lo, hi) != tabulated[axis]
        )  # fmt: skip
        print(f"domain          {reach} (beyond the tabulated: the exact kernel)")
    print(f"interpolation   {attrs['interpolation']}")
    print(f"measured error  {attrs['interpolation_error']}")
    print("checksums       ok (data arrays; manifest where present)")
    return 0


def warm() -> float:
    """Compile (or load from numba's cache) every compiled loop the matrices use: the
    table lookups, the fills of equal and swept grids, the exact kernel (beyond the
    table, at the lowest frequencies, between planes and strips of other widths).
    Returns the seconds it took."""
    import warnings

    import numpy as np

    import houbolt_tables as ht
    from houbolt_tables._compiled_cache import without_notice

    without_notice()
    start = time.perf_counter()
    table = ht.load_table()
    half = ht.Symmetry.SYMMETRIC
    swept = ht.Planform.trapezoid(1.0, 0.5, 1.0, sweep_le_deg=30.0)
    tail = ht.Planform.trapezoid(0.5, 0.3, 0.5, origin=(2.0, 0.0, 0.3))
    unequal = swept.grid(3, 3, span_divisions=[0, 0.3, 0.7, 1], symmetry=half)
    grids = [
        ht.Planform.rectangle(1.0, 1.0).grid(3, 3, symmetry=half),
        swept.grid(3, 3, symmetry=half),
        ht.BoxGrid.combine([unequal, tail.grid(2, 2, symmetry=half)]),
    ]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # coarse grids: beside the point here
        for grid in grids:
            ht.normalwash_matrix(grid, table, mach=0.5, k=[0.0, 0.001, 0.3, 3.0], ref_chord=1.0)
        table.kbar(np.array([0.5, -1.0]), np.array([1, 100]), 0.3, 0.5)
    return time.perf_counter() - start


def _cmd_warm(args: argparse.Namespace) -> int:
    del args  # no options
    print(f"compiled code ready in {warm():.1f} s (numba's cache)")
    return 0


def _cmd_docs(args: argparse.Namespace) -> int:
    folder = _data.folder("docs")
    if args.page is None:
        print(folder)
        return 0
    page = folder / (args.page if args.page.endswith(".md") else f"{args.page}.md")
    if not page.is_file():
        pages = sorted(p.stem for p in folder.glob("*.md"))
        print(f"houbolt-tables: error: no docs page {args.page!r}: the pages are "
              f"{', '.join(pages)}", file=sys.stderr)  # fmt: skip
        return 2
    print(page)
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The top-level parser: the runtime's subcommands, and the others listed for --help."""
    parser = argparse.ArgumentParser(
        prog="houbolt-tables",
        description="Tables of Houbolt's strip-averaged kernel, and Nastran decks run on them.",
    )
    sub = parser.add_subparsers(dest="command", required=True)
    info = sub.add_parser(
        "info",
        help="describe a table",
        description="Format, versions, the table's own domain, the lookups' reach beyond it, "
        "interpolation and checksum status of a table.",
        epilog="examples:\n  houbolt-tables info\n  houbolt-tables info ci.h5",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    info.add_argument("path", nargs="?", help="table file (default: the shipped table)")
    info.set_defaults(func=_cmd_info)
    ready = sub.add_parser(
        "warm",
        help="compile the package's numba code ahead of its first use",
        description="Compile (or load from numba's cache) every compiled loop the matrices "
        "use, so that a first call does not wait for it; `make tables` runs it.",
    )
    ready.set_defaults(func=_cmd_warm)
    docs = sub.add_parser(
        "docs",
        help="where the documentation is (the pages error messages cite)",
        description="Print the folder of the documentation's pages, or the path of one "
        "(theory, tables, nastran, aeroelasticity, architecture, validation, ...): the "
        "docs/NAME.md that messages and docstrings cite, installed with the package.",
        epilog="examples:\n  houbolt-tables docs\n  less $(houbolt-tables docs theory)",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    docs.add_argument("page", nargs="?", help="a page's name (theory or theory.md)")
    docs.set_defaults(func=_cmd_docs)
    for name, what in {**GENERATOR, **NASTRAN}.items():
        # Listed here; their own parsers read the rest of the line.
        sub.add_parser(name, help=what, add_help=False)
    return parser


def _generator(argv: list[str]) -> int:
    try:
        from tablegen import cli
    except ImportError as exc:
        raise ImportError(
            f"{argv[0]} is the generator's and needs its extra: pip install "
            f'"houbolt-tables[generate]" ({exc})'
        ) from None
    return cli.main(argv)


def _nastran(argv: list[str]) -> int:
    from houbolt_tables.interop import nastran

    commands = {
        "flutter": nastran.flutter_command,
        "trim": nastran.trim_command,
        "qhh": nastran.qhh_command,
    }
    command = commands[argv[0]]
    return command(argv[1:])


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``houbolt-tables`` console script."""
    argv = sys.argv[1:] if argv is None else list(argv)
    try:
        if argv and argv[0] in GENERATOR:
            return _generator(argv)
        if argv and argv[0] in NASTRAN:
            return _nastran(argv)
        args = build_parser().parse_args(argv)
        return args.func(args)
    except (ValueError, OSError, ImportError) as exc:
        print(f"houbolt-tables: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
