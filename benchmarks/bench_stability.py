"""Stability benchmark: every built-in with every orderable op-amp family, as the compile chain
builds it (isolation resistors and feedback capacitors of ``circuit.passes.compensation``),
measured in ngspice.

Per build and stage: the design model's capacitor and isolation resistor, the ngspice
loop-gain crossover and phase margin at the worst operating point (``validation.stability``:
Middlebrook injection inside the AC macro-model, 200 pF and the 10 kOhm load on every tendon
output, each rectifier diode conducting in turn), and per build the largest step overshoot
(``validation.steps``) and the 1 kHz error bound of the capacitors
(``circuit.passes.delay_error``). Prints a Markdown table (docs/hardware.md, "Stability").

Run: ``PYTHONPATH=$PWD .venv/bin/python benchmarks/bench_stability.py`` (``--specs``,
``--opamps``: comma lists; default all built-ins and families).
"""

from __future__ import annotations

import argparse
from dataclasses import replace

from resolver_circuits.circuit.compile import build
from resolver_circuits.circuit.passes.compensation import added_error_pct_fs, loop_designs
from resolver_circuits.parts.capacitors import capacitor_value
from resolver_circuits.parts.opamps import OPAMPS
from resolver_circuits.spec import BUILTINS, builtin
from resolver_circuits.spice.session import NgspiceSession
from resolver_circuits.validation.stability import stability
from resolver_circuits.validation.steps import step_overshoots


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    families = [k.value for k, f in OPAMPS.items() if f.quad]
    parser.add_argument("--specs", default=",".join(BUILTINS))
    parser.add_argument("--opamps", default=",".join(families))
    args = parser.parse_args()
    print("| spec | op-amp | stage | C_f | R_iso | crossover (MHz) | phase margin (deg) |")
    print("|---|---|---|---|---|---|---|")
    summary = []
    with NgspiceSession(workers=1, timeout_s=120.0) as session:
        for name in args.specs.split(","):
            for family in args.opamps.split(","):
                spec = builtin(name)
                circuit = build(spec, options=replace(spec.circuit, opamp=family)).circuit
                designs = {d.stage: d for d in loop_designs(circuit)}
                measured = {w.stage: w for w in stability(circuit, session).worst()}
                for stage in circuit.stages:
                    d, w = designs[stage.name], measured[stage.name]
                    cap = capacitor_value(d.farad) if d.farad else "-"
                    iso = f"{d.isolation_ohm:g}" if d.isolation_ohm else "-"
                    print(
                        f"| {name} | {family} | {stage.name} | {cap} | {iso} | "
                        f"{w.crossover_hz / 1e6:.2f} | {w.phase_margin_deg:.1f} |"
                    )
                steps = step_overshoots(circuit, session)
                error = max(added_error_pct_fs(circuit, designs).values())
                worst = min(w.phase_margin_deg for w in measured.values())
                overshoot = max(o.overshoot_pct for o in steps)
                summary.append((name, family, worst, overshoot, error))
    print()
    print(
        "| spec | op-amp | worst phase margin (deg) | max step overshoot (%) "
        "| 1 kHz error bound (% FS) |"
    )
    print("|---|---|---|---|---|")
    for name, family, worst, overshoot, error in summary:
        print(f"| {name} | {family} | {worst:.1f} | {overshoot:.1f} | {error:.3f} |")


if __name__ == "__main__":
    main()
