"""Field specifications: what a wire message field may hold, checked on encode and on decode.

Each spec's `check(where, value)` returns the value normalised to its Python type (numpy
integers to `int`, lists to tuples, ...) or raises `WireError` naming the field and the value.
The same checks run on both sides, so a message that encodes also decodes.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, cast

import numpy as np

from sparkd_client.wire.errors import WireError

INT64_MIN = -(2**63)
INT64_MAX = 2**63 - 1

# A zenoh key chunk we accept for robot ids and component names: a strict subset of what zenoh
# allows, so ids never need escaping in key expressions, file names or Prometheus labels.
CHUNK_RE = re.compile(r"[A-Za-z0-9_.\-]{1,64}")


def _short(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _is_int(value: object) -> bool:
    return isinstance(value, int | np.integer) and not isinstance(value, bool | np.bool_)


@dataclass(frozen=True, slots=True)
class IntField:
    min: int = 0
    max: int = INT64_MAX

    def check(self, where: str, value: object) -> int:
        if not _is_int(value):
            raise WireError(f"{where}: expected int, got {type(value).__name__} {_short(value)}")
        out = int(cast(int, value))
        if not self.min <= out <= self.max:
            raise WireError(f"{where}: {out} outside [{self.min}, {self.max}]")
        return out


@dataclass(frozen=True, slots=True)
class FloatField:
    min: float = -math.inf
    max: float = math.inf
    positive: bool = False  # strictly > 0 (e.g. a tick's dt)

    def check(self, where: str, value: object) -> float:
        if not (isinstance(value, float | np.floating) or _is_int(value)):
            raise WireError(f"{where}: expected float, got {type(value).__name__} {_short(value)}")
        try:
            out = float(value)  # type: ignore[arg-type]
        except OverflowError as exc:  # an int too large for a double
            raise WireError(f"{where}: {_short(value)} does not fit a float") from exc
        if not math.isfinite(out):
            raise WireError(f"{where}: not finite ({out})")
        if not self.min <= out <= self.max or (self.positive and out <= 0.0):
            bound = "> 0" if self.positive else f"in [{self.min}, {self.max}]"
            raise WireError(f"{where}: {out} not {bound}")
        return out


@dataclass(frozen=True, slots=True)
class BoolField:
    def check(self, where: str, value: object) -> bool:
        if not isinstance(value, bool | np.bool_):
            raise WireError(f"{where}: expected bool, got {type(value).__name__} {_short(value)}")
        return bool(value)


@dataclass(frozen=True, slots=True)
class StrField:
    max_len: int
    min_len: int = 0
    pattern: re.Pattern[str] | None = None

    def check(self, where: str, value: object) -> str:
        if not isinstance(value, str):
            raise WireError(f"{where}: expected str, got {type(value).__name__} {_short(value)}")
        if not self.min_len <= len(value) <= self.max_len:
            raise WireError(
                f"{where}: length {len(value)} outside [{self.min_len}, {self.max_len}]"
            )
        if self.pattern is not None and not self.pattern.fullmatch(value):
            raise WireError(f"{where}: {_short(value)} does not match {self.pattern.pattern}")
        return value


@dataclass(frozen=True, slots=True)
class IntTupleField:
    max_len: int
    min_len: int = 0
    item: IntField = IntField()

    def check(self, where: str, value: object) -> tuple[int, ...]:
        if not isinstance(value, tuple | list):
            raise WireError(f"{where}: expected a sequence of int, got {type(value).__name__}")
        if not self.min_len <= len(value) <= self.max_len:
            raise WireError(
                f"{where}: length {len(value)} outside [{self.min_len}, {self.max_len}]"
            )
        return tuple(self.item.check(f"{where}[{i}]", x) for i, x in enumerate(value))


@dataclass(frozen=True, slots=True)
class FloatMapField:
    max_items: int
    max_key_len: int = 64
    item: FloatField = FloatField()

    def check(self, where: str, value: object) -> dict[str, float]:
        if not isinstance(value, Mapping):
            raise WireError(f"{where}: expected a map str -> float, got {type(value).__name__}")
        if len(value) > self.max_items:
            raise WireError(f"{where}: {len(value)} entries, at most {self.max_items}")
        out: dict[str, float] = {}
        for key, x in value.items():
            if not isinstance(key, str) or not 1 <= len(key) <= self.max_key_len:
                raise WireError(f"{where}: bad key {_short(key)}")
            out[key] = self.item.check(f"{where}[{key!r}]", x)
        return out


@dataclass(frozen=True, slots=True)
class ArrayField:
    """A numpy array of one dtype; `dims` gives each axis's inclusive (min, max) length."""

    dtype: np.dtype[Any]
    dims: tuple[tuple[int, int], ...]

    @property
    def shape_text(self) -> str:
        return "(" + ",".join(str(a) if a == b else f"{a}..{b}" for a, b in self.dims) + ")"

    def check(self, where: str, value: object) -> np.ndarray[Any, Any]:
        if not isinstance(value, np.ndarray):
            raise WireError(f"{where}: expected ndarray, got {type(value).__name__}")
        if value.dtype != self.dtype:
            raise WireError(f"{where}: dtype {value.dtype.str}, expected {self.dtype.str}")
        if value.ndim != len(self.dims) or not all(
            lo <= n <= hi for n, (lo, hi) in zip(value.shape, self.dims, strict=True)
        ):
            raise WireError(f"{where}: shape {value.shape}, expected {self.shape_text}")
        # One vectorised pass; float16 is checked through its bit pattern (exponent all ones =
        # inf or nan), which is several times faster than np.isfinite on half floats.
        if self.dtype.kind == "f" and value.size:
            if self.dtype.itemsize == 2:
                bad = bool(((value.view(np.uint16) & 0x7C00) == 0x7C00).any())
            else:
                bad = not np.isfinite(value).all()
            if bad:
                raise WireError(f"{where}: contains nan or inf")
        return value


Field = IntField | FloatField | BoolField | StrField | IntTupleField | FloatMapField | ArrayField
