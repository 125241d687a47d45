"""Regenerate the generated files that are committed: the parts record
(resolver_circuits/specs/parts_chosen.json: ``build``'s part choice for every built-in spec,
the documented board and every built-in scenario, minutes in ngspice), then from it netlists/,
the docs images and the KiCad example project in docs/kicad/.

Run with ``make generated``; ``--reuse-parts`` keeps the committed record (quick, for
iterating on writers). ``tests/test_generated.py`` and ``tests/test_schematic.py`` fail when
the files are stale.
"""

from __future__ import annotations

import sys
from pathlib import Path

import mujoco
import numpy as np

from resolver_circuits.circuit.ideal.behavioral import NetlistBundle
from resolver_circuits.commands.artifacts import doc_files, record_parts, shipped_netlists
from resolver_circuits.commands.chosen_parts import circuit_with, default_parts, record_path
from resolver_circuits.commands.files import write_files
from resolver_circuits.dynamics.drawing import planar_drawing
from resolver_circuits.dynamics.plots import plot_planar_model
from resolver_circuits.dynamics.run_csv import trajectory_csv
from resolver_circuits.dynamics.scenario import resolve_scenario, scenario_path
from resolver_circuits.figures import svg_bytes
from resolver_circuits.spec import Spec
from resolver_circuits.validation.replay import replay
from resolver_circuits.validation.replay_files import replay_files
from resolver_circuits.validation.simulation import simulate
from resolver_circuits.validation.simulation_files import simulation_files
from resolver_circuits.validation.torque_log import parse_torque_log

ROOT = Path(__file__).resolve().parent.parent


def _default_circuit(spec: Spec) -> tuple[str, NetlistBundle]:
    """The circuit ``simulate``/``replay`` check by default (the parts ``build`` chooses)."""
    options, line = default_parts(spec)
    print(f"{spec.name}: {line}", file=sys.stderr)
    return circuit_with(spec, options)


def _svgs(files: dict[str, str | bytes]) -> dict[str, bytes]:
    return {n: d for n, d in files.items() if n.endswith(".svg") and isinstance(d, bytes)}


def dynamics_figures() -> dict[str, bytes]:
    """The Section 6 figures of docs/dynamics.md (default scenario, its circuit with the parts
    ``build`` chooses checked along the run) and its circuit-in-the-loop figure for
    docs/robots.md."""
    scenario = resolve_scenario("paper-3dof")
    circuit = _default_circuit(scenario.spec)
    return _svgs(simulation_files(simulate(scenario, circuit, circuit_in_loop=True)))


def robots_figures() -> dict[str, bytes]:
    """docs/robots.md: the finger2 model, both fingers with their circuits (the parts ``build``
    chooses) in the loop, and finger2's digital run replayed through its circuit."""
    model = mujoco.MjModel.from_xml_path(str(scenario_path("finger2").with_suffix(".xml")))
    poses = [("q = (0, 0)", np.zeros(2)), ("q = (60, 80) deg", np.deg2rad([60.0, 80.0]))]
    drawings = [(label, planar_drawing(model, q)) for label, q in poses]
    figures = {"finger2-model.svg": svg_bytes(plot_planar_model(drawings, "finger2.xml"))}
    for name in ("finger2", "finger4"):
        scenario = resolve_scenario(name)
        circuit = _default_circuit(scenario.spec)
        result = simulate(scenario, circuit, circuit_in_loop=True)
        figures[f"{name}-circuit-in-loop.svg"] = _svgs(simulation_files(result))[
            f"{name}-circuit-in-loop.svg"
        ]
        if name == "finger2":
            csv = trajectory_csv(result.experiment.with_bias, scenario.spec.structure.tendons)
            log = parse_torque_log(
                csv,
                scenario.spec.structure.joints,
                result.experiment.bias_n,
                "finger2-with-pretension.csv",
            )
            figures["finger2-replay.svg"] = _svgs(
                replay_files(replay(scenario.spec, circuit, log))
            )["replay.svg"]
    return figures


def main() -> None:
    written = []
    if "--reuse-parts" not in sys.argv[1:]:
        record = record_parts(lambda line: print(line, file=sys.stderr, flush=True))
        written += write_files(record_path().parent, {record_path().name: record.to_json()})
    written += write_files(ROOT / "netlists", shipped_netlists())
    docs = doc_files()
    images = {**docs["images"], **dynamics_figures(), **robots_figures()}
    written += write_files(ROOT / "docs" / "images", images)
    written += write_files(ROOT / "docs" / "kicad", docs["kicad"])
    for path in written:
        print(path.relative_to(ROOT))


if __name__ == "__main__":
    main()
