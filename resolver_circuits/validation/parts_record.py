"""What the part choice picked, recorded: the ``PartsRecord`` of the built-in specs, the
documented board and the built-in scenarios (``resolver_circuits/specs/parts_chosen.json``).

``build`` chooses the op-amp grade and resistor family by a Monte Carlo (``validation.choose``)
that takes tens of seconds. The committed examples, and ``simulate``/``replay`` of a built-in
spec or scenario, use the parts that choice picks; ``scripts/update_generated.py`` runs it once
per target and records what it picked (``validation.picked_parts.ChosenParts``), with the hash
of the request it was asked for (the spec with ``build``'s options before the choice, hashed as
the title block's ``spec sha256`` is) and of its study. An entry applies to that exact request
and study only; anything else runs the choice. ``tests/test_generated.py`` checks that every
entry's hashes are those of today's targets, and a slow test reruns one-dof's choice.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from typing import Any

from resolver_circuits.errors import CircuitError
from resolver_circuits.jsontext import canonical_json, json_text
from resolver_circuits.parts.opamps import OPAMPS
from resolver_circuits.parts.types import OpAmpKey
from resolver_circuits.validation.choose import Choice, Study
from resolver_circuits.validation.picked_parts import ChosenParts

RECORD_FILE = "parts_chosen.json"
#: The fields of a ``Study`` that can change what the choice picks (not how it is run).
_STUDY_FIELDS = (
    "draws",
    "seed",
    "temperature_c",
    "distribution",
    "points",
    "bandwidth_hz",
    "driver_bandwidth_hz",
    "require_dynamics",
    "yield_method",
    "linear_boards",
)


@dataclass(frozen=True, slots=True)
class RecordEntry:
    """One recorded part choice: for the request with ``request_sha256`` and the study with
    ``study_sha256``, the choice picked ``parts`` (``met_goal``: at a 99% yield; otherwise
    ``parts`` are the best it found, as ``build`` writes them)."""

    name: str
    request_sha256: str
    study_sha256: str
    parts: ChosenParts
    met_goal: bool

    @classmethod
    def of_choice(cls, name: str, request_sha256: str, study: Study, choice: Choice) -> RecordEntry:
        best = choice.best.build.circuit.options
        met = choice.chosen is not None
        return cls(name, request_sha256, study_sha256(study), ChosenParts.of(best), met)


@dataclass(frozen=True, slots=True)
class PartsRecord:
    """Recorded part choices, in the order they were recorded; names are unique."""

    entries: tuple[RecordEntry, ...]

    def __post_init__(self) -> None:
        names = [e.name for e in self.entries]
        if len(set(names)) != len(names):
            raise CircuitError(f"the parts record names an entry twice: {names}")

    def lookup(self, request_sha256: str, study: Study) -> RecordEntry | None:
        """The entry of this request and study, or None."""
        study_hash = study_sha256(study)
        hits = (
            e
            for e in self.entries
            if e.request_sha256 == request_sha256 and e.study_sha256 == study_hash
        )
        return next(hits, None)

    def entry(self, name: str) -> RecordEntry:
        """The entry called ``name`` (CircuitError if none)."""
        for e in self.entries:
            if e.name == name:
                return e
        raise CircuitError(f"the parts record has no entry {name!r}; run make generated")

    def to_json(self) -> str:
        return json_text({"entries": [_entry_document(e) for e in self.entries]})

    @classmethod
    def from_json(cls, text: str, source: str = RECORD_FILE) -> PartsRecord:
        """Parse the record (CircuitError, one line, when it is not one)."""
        try:
            data = json.loads(text)
            entries = tuple(_entry(item) for item in data["entries"])
        except (json.JSONDecodeError, KeyError, TypeError, ValueError) as exc:
            raise CircuitError(f"{source} is not a parts record: {exc}") from None
        return cls(entries)


def study_sha256(study: Study) -> str:
    """SHA-256 (16 hex digits) of the study fields that can change the choice."""
    fields = {name: getattr(study, name) for name in _STUDY_FIELDS}
    text = canonical_json({k: getattr(v, "value", v) for k, v in fields.items()})
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]


def _entry_document(entry: RecordEntry) -> dict[str, Any]:
    return {
        "name": entry.name,
        "request_sha256": entry.request_sha256,
        "study_sha256": entry.study_sha256,
        "opamp": entry.parts.opamp.value,
        "opamp_grade": entry.parts.grade,
        "resistor_family": entry.parts.resistors,
        "met_goal": entry.met_goal,
    }


def _entry(item: dict[str, Any]) -> RecordEntry:
    opamp = str(item["opamp"])
    if opamp not in OPAMPS:
        raise ValueError(f"unknown op-amp family {opamp!r}")
    parts = ChosenParts(OpAmpKey(opamp), str(item["opamp_grade"]), str(item["resistor_family"]))
    return RecordEntry(
        str(item["name"]),
        str(item["request_sha256"]),
        str(item["study_sha256"]),
        parts,
        bool(item["met_goal"]),
    )
