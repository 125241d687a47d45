"""Properties of the whole ``build`` (BOM, KiCad project, drawings): any structure of the
benchmark's kinds builds into orderable parts with the catalogue's cheapest and tightest
resistor families, and any controllable structure either builds so or fails with one line.

Hypothesis draws few examples (derandomized: the same ones on every run), each the very
command users run with a forced grade (no ngspice part choice); ``benchmarks/bench_build.py``
runs 1,100 structures per family. Three whole builds per test: 1.4 s and 0.6 s on an idle
machine, so not marked slow. The examples drawn build (every one of them, checked when
the tests were written), so the one-line branch is not what the second test passes on.
"""

from __future__ import annotations

import csv
import io
import json
import tempfile
from contextlib import redirect_stderr, redirect_stdout
from fractions import Fraction
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from resolver_circuits.cli import main
from resolver_circuits.core.samples import SAMPLE_KINDS
from resolver_circuits.core.structure import Structure
from resolver_circuits.parts.passives import RESISTORS
from tests.conftest import controllable_structures, sample_spec

FAMILIES = sorted(
    {
        min(RESISTORS.values(), key=lambda f: f.price_usd).key,
        min(RESISTORS.values(), key=lambda f: (f.tolerance_pct, f.tcr_ppm_per_k)).key,
    }
)
BUILDS = settings(
    max_examples=3,
    derandomize=True,
    database=None,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)


def _number(x: object) -> str:
    if isinstance(x, Fraction) and x.denominator == 1:
        return str(x.numerator)
    return repr(float(x))  # type: ignore[arg-type]


def _spec_text(structure: Structure, box_nm: tuple[float, ...]) -> str:
    rows = ", ".join("[" + ", ".join(_number(x) for x in r) + "]" for r in structure.matrix)
    radii = ", ".join(repr(float(r)) for r in structure.radii)
    box = ", ".join(repr(float(t)) for t in box_nm)
    return f'name = "p"\nstructure = [{rows}]\nradii = [{radii}]\nmax_torque = [{box}]\n'


def _build(spec_text: str, family: str) -> tuple[int, str, dict[str, object] | None, int]:
    """Exit status, stderr, circuit.json (None without it) and the resistors bom.csv orders."""
    with tempfile.TemporaryDirectory() as folder:
        spec, out = Path(folder) / "spec.toml", Path(folder) / "out"
        spec.write_text(spec_text, encoding="utf-8")
        argv = ["build", str(spec), "-o", str(out), "--grade", "TL074C", "--resistors", family]
        err = io.StringIO()
        with redirect_stderr(err), redirect_stdout(io.StringIO()):
            status = main(argv)
        if not out.exists():
            return status, err.getvalue(), None, 0
        assert (out / "p.kicad_sch").is_file() and (out / "p.net").is_file()
        document = json.loads((out / "circuit.json").read_text("utf-8"))
        rows = csv.DictReader(io.StringIO((out / "bom.csv").read_text("utf-8")))
        ordered = sum(
            int(r["Quantity"]) for r in rows if r["Designators"].startswith("R") and r["MPN"]
        )
        return status, err.getvalue(), document, ordered


@BUILDS
@given(
    st.sampled_from(SAMPLE_KINDS),
    st.integers(0, 10**6),
    st.integers(2, 3),
    st.sampled_from(FAMILIES),
)
def test_seeded_structures_build_into_orderable_parts(
    kind: str, seed: int, n: int, family: str
) -> None:
    spec = sample_spec(kind, seed, n)
    status, err, document, ordered = _build(_spec_text(spec.structure, spec.max_torque_nm), family)
    assert status == 0, err
    assert document is not None
    counts = document["counts"]
    assert isinstance(counts, dict) and ordered == counts["resistors"] > 0


@BUILDS
@given(
    controllable_structures(max_joints=3),
    st.lists(st.floats(0.01, 5.0), min_size=3, max_size=3),
    st.sampled_from(FAMILIES),
)
def test_any_structure_builds_orderable_or_fails_in_one_line(
    structure: Structure, box: list[float], family: str
) -> None:
    text = _spec_text(structure, tuple(box[: structure.n_joints]))
    status, err, document, ordered = _build(text, family)
    if status == 0:
        assert document is not None
        counts = document["counts"]
        assert isinstance(counts, dict) and ordered == counts["resistors"] > 0
    else:
        assert status == 2 and document is None
        assert len(err.strip().splitlines()) == 1 and err.startswith("resolver-circuits: error:")
