"""What every table spec shares: checked field types, canonical JSON, file name, pad."""

from __future__ import annotations

import json
from dataclasses import asdict, fields
from pathlib import Path


class JsonSpec:
    """What every table spec (a frozen dataclass of str, int and float fields whose
    table is ``{name}-{version}.h5``) has: checked field types, canonical JSON, the
    file name and the stencil's pad."""

    def _check_types(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            kind = {"str": str, "int": int, "float": (int, float)}[f.type]
            if not isinstance(value, kind) or isinstance(value, bool):
                raise ValueError(f"{type(self).__name__}.{f.name} must be {f.type}, got {value!r}")

    @classmethod
    def from_json(cls, text: str):
        """A spec from its JSON (as written by :meth:`to_json`)."""
        data = json.loads(text)
        unknown = set(data) - {f.name for f in fields(cls)}
        if unknown:
            raise ValueError(f"unknown {cls.__name__} fields: {sorted(unknown)}")
        return cls(**data)

    @classmethod
    def load(cls, path: str | Path):
        """A spec from a JSON file."""
        return cls.from_json(Path(path).read_text())

    def to_json(self) -> str:
        """Canonical JSON (sorted keys), stored in the file (and the chunk cache)."""
        return json.dumps(asdict(self), sort_keys=True)

    @property
    def filename(self) -> str:
        return f"{self.name}-{self.version}.h5"

    @property
    def pad(self) -> int:
        """Nodes beyond each end of an axis, so that every point inside has a centred
        stencil of ``order`` nodes."""
        return self.order // 2 - 1
