"""Provenance: where a primitive came from, stored in its file."""

from __future__ import annotations

from dataclasses import dataclass

from common.yaml_spec import SPEC_CONFIG

__all__ = ("Provenance",)


@dataclass(frozen=True, slots=True, kw_only=True)
class Provenance:
    """The demonstrations a primitive was learned from, and when.

    Attributes:
        demonstrations: the demonstration files, relative to the checkout when
            they lie inside it.
        learned_at: when it was learned, ISO 8601 with time zone.
        lucy_version: the Lucy version that learned it.
        synthetic: true when the demonstrations were generated, not recorded: such
            a primitive is a stand-in, to be replaced by one learned from a real
            recording.
        note: free text (how the demonstrations were made, what to replace).
    """

    __pydantic_config__ = SPEC_CONFIG

    demonstrations: tuple[str, ...] = ()
    learned_at: str = ""
    lucy_version: str = ""
    synthetic: bool = False
    note: str = ""
