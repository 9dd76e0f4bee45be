"""Primitive files: a DMP with every parameter it was learned with, in YAML.

Schema version 1 (documented in docs/primitives.md)::

    schema_version: 1
    formulation: hoffmann            # or ijspeert
    frame: base_footprint
    dims: [x, y, z, roll, pitch, yaw]
    duration_s: 5.0                  # demonstrated duration (tau)
    start: [...]                     # demonstrated start, one value per dim
    goal: [...]                      # demonstrated goal
    parameters: {alpha_x: 4.605..., alpha_y: 25.0, beta_y: 6.25, n_basis: 50}
    basis: {centres: [...], widths: [...]}   # n_basis each
    weights: {x: [...], y: [...], ...}       # n_basis per dim
    learning: {regression: ridge, ridge_lambda: 1.0e-10, n_samples: null, noise: auto}
    provenance: {demonstrations: [...], learned_at: ..., lucy_version: ...,
                 synthetic: false, note: ...}

Floats are written with the shortest representation that reads back to the same
number, so a saved and reloaded primitive rolls out identically.
"""

from __future__ import annotations

import io
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from ruamel.yaml import YAML
from ruamel.yaml.comments import CommentedMap, CommentedSeq

from common.yaml_spec import SPEC_CONFIG, line_of
from primitives._versioned_file import load_versioned
from primitives.basis import BasisFunctions
from primitives.dmp import DMP
from primitives.errors import (
    InvalidArgumentError,
    PrimitiveFileError,
)
from primitives.formulation import Formulation
from primitives.learning import LearningOptions
from primitives.provenance import Provenance

__all__ = ("SCHEMA_VERSION", "load_primitive", "save_primitive")

#: The largest magnitude each part of a primitive file may hold: far beyond any
#: learned primitive (weights ~1e3, positions ~1 m), far below a float's overflow in
#: a rollout.
_LIMITS: dict[str, float] = {
    "duration_s": 1e4,
    "start": 1e3,
    "goal": 1e3,
    "parameters": 1e6,
    "basis": 1e6,
    "weights": 1e9,
}

#: The primitive-file schema this Lucy writes and reads.
SCHEMA_VERSION: int = 1

_HEADER = (
    "Lucy primitive file (schema 1, docs/primitives.md): a DMP and every parameter\n"
    "it was learned with. Written by `lucy primitive learn`; edit with care."
)


@dataclass(frozen=True, slots=True, kw_only=True)
class _ParametersSpec:
    __pydantic_config__ = SPEC_CONFIG
    alpha_x: float
    alpha_y: float
    beta_y: float
    n_basis: int


@dataclass(frozen=True, slots=True, kw_only=True)
class _BasisSpec:
    __pydantic_config__ = SPEC_CONFIG
    centres: tuple[float, ...]
    widths: tuple[float, ...]


@dataclass(frozen=True, slots=True, kw_only=True)
class _PrimitiveSpec:
    __pydantic_config__ = SPEC_CONFIG
    schema_version: int
    formulation: Formulation
    frame: str
    dims: tuple[str, ...]
    duration_s: float
    start: tuple[float, ...]
    goal: tuple[float, ...]
    parameters: _ParametersSpec
    basis: _BasisSpec
    weights: dict[str, tuple[float, ...]]
    learning: LearningOptions | None = None
    provenance: Provenance | None = None


def load_primitive(path: str | Path) -> DMP:
    """Read and validate a primitive file.

    Args:
        path: the YAML file.

    Returns:
        The primitive.

    Raises:
        PrimitiveFileError: missing file, bad YAML, unknown or missing keys, wrong
            types, inconsistent lengths or non-finite numbers (file and line).
        UnsupportedSchemaError: ``schema_version`` is not 1.
    """
    path = Path(path)
    spec, data = load_versioned(
        path,
        _PrimitiveSpec,
        what="primitive file",
        schema_version=SCHEMA_VERSION,
        error=PrimitiveFileError,
        not_a_mapping="a primitive file must be a mapping of keys",
        fix="Start from a file written by `lucy primitive learn`",
    )
    _check(spec, data, path)
    try:
        return DMP(
            dims=spec.dims,
            frame=spec.frame,
            formulation=spec.formulation,
            alpha_x=spec.parameters.alpha_x,
            alpha_y=spec.parameters.alpha_y,
            beta_y=spec.parameters.beta_y,
            basis=BasisFunctions(
                centres=np.array(spec.basis.centres), widths=np.array(spec.basis.widths)
            ),
            weights=np.array([spec.weights[d] for d in spec.dims]),
            start=np.array(spec.start),
            goal=np.array(spec.goal),
            duration_s=spec.duration_s,
            learning=spec.learning,
            provenance=spec.provenance,
        )
    except InvalidArgumentError as exc:
        raise PrimitiveFileError(str(exc), source=path) from exc


def _check(spec: _PrimitiveSpec, data: Any, path: Path) -> None:
    """Semantic checks that the schema cannot express, each with its line."""

    def fail(problem: str, loc: tuple[str | int, ...], fix: str) -> PrimitiveFileError:
        return PrimitiveFileError(
            problem, source=path, line=line_of(data, loc), fix=fix
        )

    dims = spec.dims
    if not dims or len(set(dims)) != len(dims) or any(not d for d in dims):
        raise fail("dims must be distinct, non-empty names", ("dims",), "Rename them")
    if not spec.frame:
        raise fail("frame is empty", ("frame",), "Name the frame, e.g. base_footprint")
    for key in ("start", "goal"):
        values = getattr(spec, key)
        if len(values) != len(dims):
            raise fail(
                f"{key} has {len(values)} values for {len(dims)} dims",
                (key,),
                "Give one value per dimension, in the order of dims",
            )
    n_basis = spec.parameters.n_basis
    for key in ("centres", "widths"):
        if len(getattr(spec.basis, key)) != n_basis:
            raise fail(
                f"basis.{key} has {len(getattr(spec.basis, key))} values, "
                f"parameters.n_basis is {n_basis}",
                ("basis", key),
                "Make every basis list n_basis long",
            )
    missing = [d for d in dims if d not in spec.weights]
    extra = [d for d in spec.weights if d not in dims]
    if missing or extra:
        raise fail(
            "weights must have one entry per dimension: "
            + "; ".join(
                p
                for p in (
                    f"missing {', '.join(missing)}" if missing else "",
                    f"not in dims: {', '.join(extra)}" if extra else "",
                )
                if p
            ),
            ("weights",),
            f"Use the keys {', '.join(dims)}",
        )
    for dim in dims:
        if len(spec.weights[dim]) != n_basis:
            raise fail(
                f"weights.{dim} has {len(spec.weights[dim])} values, n_basis is "
                f"{n_basis}",
                ("weights", dim),
                "Re-learn the primitive; weights must match the basis",
            )
    numbers: list[tuple[tuple[str | int, ...], tuple[float, ...]]] = [
        (("duration_s",), (spec.duration_s,)),
        (("start",), spec.start),
        (("goal",), spec.goal),
        (("parameters", "alpha_x"), (spec.parameters.alpha_x,)),
        (("parameters", "alpha_y"), (spec.parameters.alpha_y,)),
        (("parameters", "beta_y"), (spec.parameters.beta_y,)),
        (("basis", "centres"), spec.basis.centres),
        (("basis", "widths"), spec.basis.widths),
        *((("weights", d), spec.weights[d]) for d in dims),
    ]
    for loc, values in numbers:
        if not all(math.isfinite(v) for v in values):
            raise fail(f"{'.'.join(map(str, loc))} is not finite", loc, "Re-learn it")
        limit = _LIMITS.get(str(loc[0]), _LIMITS["parameters"])
        if any(abs(v) > limit for v in values):
            raise fail(
                f"{'.'.join(map(str, loc))} holds a value beyond +-{limit:g} (a "
                "rollout would overflow)",
                loc,
                "Re-learn it",
            )
    positive = {
        ("duration_s",): spec.duration_s,
        ("parameters", "alpha_x"): spec.parameters.alpha_x,
        ("parameters", "alpha_y"): spec.parameters.alpha_y,
        ("parameters", "beta_y"): spec.parameters.beta_y,
    }
    for loc, value in positive.items():
        if value <= 0.0:
            raise fail(
                f"{'.'.join(loc)} must be > 0, got {value}", loc, "Fix the value"
            )
    if n_basis < 2:
        raise fail(
            "parameters.n_basis must be >= 2", ("parameters", "n_basis"), "Re-learn"
        )
    if any(w <= 0.0 for w in spec.basis.widths):
        raise fail("basis.widths must be > 0", ("basis", "widths"), "Re-learn it")
    if any(not 0.0 < c <= 1.0 for c in spec.basis.centres):
        raise fail(
            "basis.centres must be phases in (0, 1]", ("basis", "centres"), "Re-learn"
        )


def save_primitive(dmp: DMP, path: str | Path) -> Path:
    """Write ``dmp`` as a schema-1 primitive file.

    Args:
        dmp: the primitive.
        path: the file (parent directories are created).

    Returns:
        The path written.
    """
    path = Path(path)
    doc = CommentedMap()
    doc["schema_version"] = SCHEMA_VERSION
    doc["formulation"] = dmp.formulation
    doc["frame"] = dmp.frame
    doc["dims"] = _flow(list(dmp.dims))
    doc["duration_s"] = dmp.duration_s
    doc["start"] = _flow(_floats(dmp.start))
    doc["goal"] = _flow(_floats(dmp.goal))
    parameters = CommentedMap(
        alpha_x=dmp.alpha_x, alpha_y=dmp.alpha_y, beta_y=dmp.beta_y, n_basis=dmp.n_basis
    )
    parameters.fa.set_flow_style()
    doc["parameters"] = parameters
    doc["basis"] = CommentedMap(
        centres=_flow(_floats(dmp.basis.centres)),
        widths=_flow(_floats(dmp.basis.widths)),
    )
    doc["weights"] = CommentedMap(
        (dim, _flow(_floats(row)))
        for dim, row in zip(dmp.dims, dmp.weights, strict=True)
    )
    if dmp.learning is not None:
        learning = CommentedMap(
            regression=dmp.learning.regression,
            ridge_lambda=dmp.learning.ridge_lambda,
            n_samples=dmp.learning.n_samples,
            noise=dmp.learning.noise,
        )
        learning.fa.set_flow_style()
        doc["learning"] = learning
    if dmp.provenance is not None:
        p = dmp.provenance
        doc["provenance"] = CommentedMap(
            demonstrations=_flow(list(p.demonstrations)),
            learned_at=p.learned_at,
            lucy_version=p.lucy_version,
            synthetic=p.synthetic,
            note=p.note,
        )
    doc.yaml_set_start_comment(_HEADER)
    path.parent.mkdir(parents=True, exist_ok=True)
    yaml = YAML(typ="rt")
    yaml.width = 100
    buffer = io.StringIO()
    yaml.dump(doc, buffer)
    # ruamel leaves a space at the end of wrapped flow-sequence lines.
    text = "\n".join(line.rstrip() for line in buffer.getvalue().splitlines())
    path.write_text(text + "\n", encoding="utf-8")
    return path


def _floats(values: np.ndarray[Any, Any]) -> list[float]:
    return [float(v) for v in values]


def _flow(values: list[Any]) -> CommentedSeq:
    seq = CommentedSeq(values)
    seq.fa.set_flow_style()
    return seq
