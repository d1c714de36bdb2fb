"""Command line: ``houbolt-tables generate | info | verify | build-shipped``."""

from __future__ import annotations

import argparse
import json
import logging
import os
import shutil
import sys
from pathlib import Path

from houbolt_tables import load_table, schema2d
from houbolt_tables.table import MANIFEST, TableNotFoundError, file_sha256
from houbolt_tables.table2d import AirfoilKernelTable, load_airfoil_table
from tablegen import generate2d
from tablegen.generate import error_metric, generate, random_bridge_points, random_points
from tablegen.generate2d import generate_airfoil
from tablegen.kernel import kbar
from tablegen.kernel2d import kbar2d
from tablegen.spec import TableSpec
from tablegen.spec2d import AirfoilTableSpec

log = logging.getLogger("houbolt-tables")

#: The specs whose tables ship in tables/ (``make tables`` rebuilds them).
SHIPPED = (TableSpec.default, AirfoilTableSpec.default)

_NAMED_SPECS = {
    "default": TableSpec.default,
    "ci": TableSpec.ci,
    "airfoil": AirfoilTableSpec.default,
    "airfoil-ci": AirfoilTableSpec.ci,
}


def _spec(text: str) -> TableSpec | AirfoilTableSpec:
    if text in _NAMED_SPECS:
        return _NAMED_SPECS[text]()
    data = json.loads(Path(text).read_text())
    kind = AirfoilTableSpec if "q_max" in data else TableSpec
    return kind.from_json(json.dumps(data))


def _build(spec, path: Path, n_jobs: int, backend: str = "loky", client=None) -> Path:
    if isinstance(spec, AirfoilTableSpec):
        if client is not None:
            raise ValueError("the 2-D table takes seconds: build it locally (no --scheduler)")
        return generate_airfoil(spec, path, n_jobs=n_jobs)
    return generate(spec, path, n_jobs=n_jobs, backend=backend, client=client)


def _cmd_generate(args: argparse.Namespace) -> int:
    spec = _spec(args.spec)
    if not args.scheduler:
        _build(spec, Path(args.out), args.jobs)
        return 0
    from distributed import Client

    with Client(args.scheduler) as client:  # closed again when the build ends or fails
        _build(spec, Path(args.out), args.jobs, "dask", client)
    return 0


def _open(path: str | None):
    """The table at ``path`` (3-D or 2-D, by its format tag), or the shipped 3-D table."""
    if path is not None and Path(path).is_file():
        import h5py

        try:
            with h5py.File(path, "r") as f:
                tag = f.attrs.get("format")
        except OSError:
            tag = None  # load_table reports the damage
        if isinstance(tag, bytes) and tag.decode() == schema2d.FORMAT_NAME:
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


def _manifest(folder: Path) -> dict:
    path = folder / MANIFEST
    return json.loads(path.read_text()) if path.is_file() else {"files": {}}


def _data_digests(path: Path) -> str:
    import h5py

    with h5py.File(path, "r") as f:
        return str(f.attrs["data_sha256"])


def _cmd_build_shipped(args: argparse.Namespace) -> int:
    folder = Path(args.tables)
    build = folder / ".build"
    build.mkdir(parents=True, exist_ok=True)
    manifest = _manifest(folder)
    status = 0
    for make_spec in SHIPPED:
        spec = make_spec()
        built = _build(spec, build / spec.filename, args.jobs)
        entry = {"sha256": file_sha256(built), "size": built.stat().st_size}
        known = manifest["files"].get(spec.filename)
        target = folder / spec.filename
        if known is None:
            os.replace(built, target)
            manifest["files"][spec.filename] = entry
            log.info("%s: new table, added to %s", target, MANIFEST)
        elif known == entry:
            os.replace(built, target)
            log.info("%s: rebuilt, identical to the manifest (sha256 %s)", target, entry["sha256"])
        else:
            same_data = target.is_file() and _data_digests(target) == _data_digests(built)
            log.error(
                "%s: the rebuild differs from the manifest (sha256 %s, expected %s)%s; "
                "the new build is kept at %s and nothing was overwritten",
                target,
                entry["sha256"],
                known["sha256"],
                " in its metadata only (the data arrays are identical)" if same_data else "",
                built,
            )
            status = 1
    (folder / MANIFEST).write_text(json.dumps(manifest, indent=2, sort_keys=True) + "\n")
    if status == 0:
        shutil.rmtree(build, ignore_errors=True)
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
        help="default, ci, airfoil, airfoil-ci, or a TableSpec / AirfoilTableSpec JSON file",
    )
    gen.add_argument("--out", required=True, help="table file to write")
    gen.add_argument("--jobs", type=int, default=-1, help="local workers (default: all cores)")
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
    ver.add_argument("--samples", type=int, default=20, help="random points (default 20)")
    ver.add_argument("--seed", type=int, default=12345, help="random seed")
    ver.set_defaults(func=_cmd_verify)

    ship = sub.add_parser(
        "build-shipped",
        help="rebuild the shipped tables and check them against the manifest",
        description="What `make tables` runs: rebuild each shipped table, compare its sha256 "
        "with tables/MANIFEST.json, and never overwrite a table that differs.",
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


if __name__ == "__main__":
    sys.exit(main())
