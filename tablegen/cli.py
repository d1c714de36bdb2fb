"""Command line: ``houbolt-tables generate | info | verify | build-shipped``."""

from __future__ import annotations

import argparse
import dataclasses
import json
import logging
import sys
from pathlib import Path

from houbolt_tables import AirfoilKernelTable, TableNotFoundError, load_airfoil_table, load_table
from houbolt_tables.lookup.airfoil import layout as airfoil_layout
from tablegen.airfoil import generate as generate2d
from tablegen.airfoil.generate import generate_airfoil
from tablegen.airfoil.kernel import kbar2d
from tablegen.airfoil.spec import AirfoilTableSpec
from tablegen.shipped import build_shipped
from tablegen.strip.generate import (
    BuildInterrupted,
    error_metric,
    generate,
    random_bridge_points,
    random_points,
    refuse_shipped_name,
)
from tablegen.strip.kernel import kbar
from tablegen.strip.spec import TableSpec

log = logging.getLogger("houbolt-tables")

#: The specs whose tables ship in tables/ (``make tables`` rebuilds them).
SHIPPED = (TableSpec.default, AirfoilTableSpec.default)

_NAMED_SPECS = {
    "default": TableSpec.default,
    "ci": TableSpec.ci,
    "airfoil": AirfoilTableSpec.default,
    "airfoil-ci": AirfoilTableSpec.ci,
}


#: ``version`` of a JSON spec that gives none. The dataclass default is the shipped
#: table's version; a custom table must not look like one of its releases. Every
#: shipped or ci table is 1.0.0 or later, so 0.0.0 (still semver, as every
#: table_version is) cannot collide with one, and says "not a release".
CUSTOM_VERSION = "0.0.0"

# Fields that only a 2-D spec has: a JSON spec with any of them is an AirfoilTableSpec.
_AIRFOIL_ONLY = {f.name for f in dataclasses.fields(AirfoilTableSpec)} - {
    f.name for f in dataclasses.fields(TableSpec)
}


def _spec(text: str) -> TableSpec | AirfoilTableSpec:
    """The named spec ``text``, or the spec in the JSON file ``text``.

    A JSON spec without ``name`` is named after the file (its stem), and one
    without ``version`` gets :data:`CUSTOM_VERSION`: a custom table never takes
    the shipped table's name and version from the dataclass defaults.
    """
    if text in _NAMED_SPECS:
        return _NAMED_SPECS[text]()
    path = Path(text)
    if not path.is_file():
        raise ValueError(
            f"--spec {text!r} is neither a named spec ({', '.join(_NAMED_SPECS)}) "
            "nor a JSON spec file"
        )
    try:
        data = json.loads(path.read_text())
    except ValueError as exc:  # JSONDecodeError, or bytes that are not text at all
        raise ValueError(f"--spec {path}: not a valid JSON file ({exc})") from exc
    if not isinstance(data, dict):
        raise ValueError(
            f"--spec {path}: a spec is a JSON object of fields, got a {type(data).__name__}"
        )
    kind = AirfoilTableSpec if set(data) & _AIRFOIL_ONLY else TableSpec
    known = [f.name for f in dataclasses.fields(kind)]
    unknown = sorted(set(data) - set(known))
    if unknown:
        raise ValueError(
            f"--spec {path}: unknown {kind.__name__} fields {unknown}; "
            f"the fields are {', '.join(known)}"
        )
    data.setdefault("name", path.stem)
    data.setdefault("version", CUSTOM_VERSION)
    try:
        return kind(**data)
    except ValueError as exc:
        raise ValueError(f"--spec {path}: {exc}") from exc


def _integer(text: str) -> int | None:
    try:
        return int(text)
    except ValueError:
        return None


def _jobs(text: str) -> int:
    """``--jobs``: -1 (all cores) or a positive number of workers."""
    jobs = _integer(text)
    if jobs is None or (jobs != -1 and jobs < 1):
        raise argparse.ArgumentTypeError(
            f"must be -1 (all cores) or a positive number of workers, got {text!r}"
        )
    return jobs


def _positive(text: str) -> int:
    """A positive integer (``--samples``)."""
    value = _integer(text)
    if value is None or value < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text!r}")
    return value


def _out_path(text: str, spec: TableSpec | AirfoilTableSpec) -> Path:
    """``--out``, checked before any work: a file in an existing folder, not named
    like a shipped table unless ``spec`` is that table's."""
    out = Path(text)
    if out.is_dir():
        raise ValueError(
            f"--out {out} is a folder: give the table file to write, such as {out / spec.filename}"
        )
    if not out.parent.is_dir():
        raise ValueError(
            f"--out {out}: the folder {out.parent} does not exist; create it first "
            "or write the table elsewhere"
        )
    refuse_shipped_name(spec, out)
    return out


def _build(spec, path: Path, n_jobs: int, backend: str = "loky", client=None) -> Path:
    if isinstance(spec, AirfoilTableSpec):  # local only: _cmd_generate refuses --scheduler
        return generate_airfoil(spec, path, n_jobs=n_jobs)
    return generate(spec, path, n_jobs=n_jobs, backend=backend, client=client)


def _cmd_generate(args: argparse.Namespace) -> int:
    spec = _spec(args.spec)
    out = _out_path(args.out, spec)
    if args.scheduler and isinstance(spec, AirfoilTableSpec):
        raise ValueError(
            f"--scheduler {args.scheduler}: the 2-D table takes seconds; build it locally "
            "(leave out --scheduler)"
        )
    try:
        if not args.scheduler:
            _build(spec, out, args.jobs)
            return 0
        from distributed import Client

        with Client(args.scheduler) as client:  # closed again when the build ends or fails
            _build(spec, out, args.jobs, "dask", client)
        return 0
    except BuildInterrupted:
        raise  # main says how many chunks are kept
    except KeyboardInterrupt:  # the 2-D table (not chunked), or before the chunks were counted
        print(
            f"interrupted: nothing was written to {out}; rerun the same command to build it",
            file=sys.stderr,
        )
        return 130


def _format_tag(path: str) -> str | None:
    """The ``format`` attribute of the HDF5 file ``path``, or None if it cannot be read."""
    import h5py

    try:
        with h5py.File(path, "r") as f:
            tag = f.attrs.get("format")
    # A damaged file makes h5py raise OSError, KeyError (a damaged object header),
    # RuntimeError or others; the reader that opens it next names the damage.
    except Exception:
        return None
    if isinstance(tag, bytes):
        return tag.decode(errors="replace")  # a damaged tag is the reader's to name
    return tag if isinstance(tag, str) else None


def _open(path: str | None):
    """The table at ``path`` (3-D or 2-D, by its format tag), or the shipped 3-D table."""
    if (
        path is not None
        and Path(path).is_file()
        and _format_tag(path) == airfoil_layout.FORMAT_NAME
    ):
        return load_airfoil_table(path)
    return load_table(path)


def _cmd_info(args: argparse.Namespace) -> int:
    table = _open(args.path)
    attrs = table.attrs
    print(f"file            {table.source} ({table.source.stat().st_size:,} bytes)")
    print(f"format          {attrs['format']} {attrs['format_version']}")
    print(f"table version   {table.version}")
    print(f"conventions     {attrs['conventions']}")
    for axis, (lo, hi) in table.domain.items():
        print(f"domain {axis:<8} [{lo:g}, {hi:g}]")
    print(f"interpolation   {attrs['interpolation']}")
    print(f"measured error  {attrs['interpolation_error']}")
    print("checksums       ok (data arrays; manifest where present)")
    return 0


def _cmd_verify(args: argparse.Namespace) -> int:
    table = _open(args.path)
    stated = json.loads(table.attrs["interpolation_error"])
    checks = []  # (what, worst error, stated error)
    if isinstance(table, AirfoilKernelTable):
        spec2d = AirfoilTableSpec.from_json(table.attrs["spec"])
        points = generate2d.random_points(spec2d, args.samples, seed=args.seed)
        error = generate2d.relative_error(table.kbar2d(*points), kbar2d(*points))
        checks.append(("random points", float(error.max()), stated["max"]))
    else:
        spec = TableSpec.from_json(table.attrs["spec"])
        points = random_points(spec, args.samples, seed=args.seed)
        error = error_metric(table.kbar(*points), kbar(*points))
        checks.append(("random points", float(error.max()), stated["max"]))
        if "bridge_max" in stated:
            points = random_bridge_points(spec, args.samples, seed=args.seed)
            error = error_metric(table.kbar(*points), kbar(*points))
            checks.append(("bridge points", float(error.max()), stated["bridge_max"]))
    report = "; ".join(
        f"worst error at {args.samples} {what} {worst:.3g} (stated {bound:.3g})"
        for what, worst, bound in checks
    )
    print(f"{table.source}: checksums ok; {report}")
    # The stated figure is the worst of thousands of points; 1.5 x leaves room for
    # a new sample's luck without letting a damaged or misread table pass.
    return 0 if all(worst <= 1.5 * bound for _, worst, bound in checks) else 1


def _cmd_build_shipped(args: argparse.Namespace) -> int:
    specs = [make_spec() for make_spec in SHIPPED]
    status, summary = build_shipped(
        args.tables, specs, lambda spec, path: _build(spec, path, args.jobs)
    )
    print(summary)
    return status


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="houbolt-tables",
        description="Build, inspect and check tables of Houbolt's strip-averaged kernel.",
    )
    sub = parser.add_subparsers(dest="command", required=True)

    gen = sub.add_parser(
        "generate",
        help="build a table (resumable)",
        description="Build a table file. Interrupted builds resume from <OUT>.parts/.",
        epilog="examples:\n  houbolt-tables generate --spec ci --out ci.h5\n"
        "  houbolt-tables generate --spec big.json --out big.h5 --scheduler tcp://host:8786",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    gen.add_argument(
        "--spec",
        default="default",
        help="default, ci, airfoil, airfoil-ci, or a TableSpec / AirfoilTableSpec JSON file "
        '(one without "name" is named after the file, one without "version" is 0.0.0)',
    )
    gen.add_argument("--out", required=True, help="table file to write (in an existing folder)")
    gen.add_argument(
        "--jobs", type=_jobs, default=-1, help="local workers, or -1 for all cores (the default)"
    )
    gen.add_argument("--scheduler", help="address of a running Dask scheduler to compute on")
    gen.set_defaults(func=_cmd_generate)

    info = sub.add_parser(
        "info",
        help="describe a table",
        description="Format, versions, domain, interpolation and checksum status of a table.",
        epilog="examples:\n  houbolt-tables info\n  houbolt-tables info ci.h5",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    info.add_argument("path", nargs="?", help="table file (default: the shipped table)")
    info.set_defaults(func=_cmd_info)

    ver = sub.add_parser(
        "verify",
        help="check a table against the direct kernel",
        description="Check the checksums and recompute random points with the direct kernel; "
        "exit status 1 if the error exceeds the table's stated accuracy.",
        epilog="examples:\n  houbolt-tables verify --samples 20\n  houbolt-tables verify ci.h5",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    ver.add_argument("path", nargs="?", help="table file (default: the shipped table)")
    ver.add_argument("--samples", type=_positive, default=20, help="random points (default 20)")
    ver.add_argument("--seed", type=int, default=12345, help="random seed")
    ver.set_defaults(func=_cmd_verify)

    ship = sub.add_parser(
        "build-shipped",
        help="rebuild the shipped tables and compare them with the shipped files",
        description="What `make tables` runs: rebuild each shipped table in TABLES/.build/ and "
        "compare it with the shipped file value by value (identical bytes, or every value "
        "within its stored precision: 1 float32 ulp, a few float64 ulp). The shipped files "
        "and TABLES/MANIFEST.json are never overwritten; a rebuild that differs beyond "
        "rounding is kept in TABLES/.build/ and reported (exit status 1).",
    )
    ship.add_argument("--tables", default="tables", help="folder of the shipped tables")
    ship.add_argument("--jobs", type=int, default=-1, help="local workers (default: all cores)")
    ship.set_defaults(func=_cmd_build_shipped)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``houbolt-tables`` console script."""
    logging.basicConfig(level=logging.INFO, format="%(levelname)s %(message)s")
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except (TableNotFoundError, ValueError, OSError) as exc:
        print(f"houbolt-tables: error: {exc}", file=sys.stderr)
        return 2
    except BuildInterrupted as stop:  # generate, build-shipped: the finished chunks are kept
        print(
            f"interrupted: {stop.kept} of {stop.total} chunks kept in {stop.parts}/; "
            "rerun the same command to resume",
            file=sys.stderr,
        )
        return 130
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
