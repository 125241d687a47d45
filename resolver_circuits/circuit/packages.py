"""Part allocation: op-amp stages packed into dual or quad packages, unused sections tied off
as grounded followers (the datasheets' recommendation for split supplies), and one decoupling
capacitor pair per package.
"""

from __future__ import annotations

from resolver_circuits.circuit.model import GROUND, VCC, VEE, Part, Section, Stage

SECTIONS = {"quad": "ABCD", "dual": "AB"}
PART_NUMBERS = {
    ("tl07x", "quad"): "TL074",
    ("tl07x", "dual"): "TL072",
    ("opa2277", "quad"): "OPA4277",
    ("opa2277", "dual"): "OPA2277",
    ("ideal", "quad"): "ideal quad op-amp (simulation only)",
    ("ideal", "dual"): "ideal dual op-amp (simulation only)",
}
DECOUPLING = "100n"


def allocate(
    stages: list[Stage], parts: list[Part], package: str, opamp: str
) -> tuple[tuple[Section, ...], list[Part]]:
    """Sections for every stage (in stage order), tie-offs, packages and decoupling parts."""
    letters = SECTIONS[package]
    count = -(-len(stages) // len(letters))
    sections: list[Section] = []
    for slot in range(count * len(letters)):
        package_designator = f"U{slot // len(letters) + 1}"
        designator = f"{package_designator}{letters[slot % len(letters)]}"
        if slot < len(stages):
            stage = stages[slot]
            sections.append(
                Section(
                    designator,
                    package_designator,
                    GROUND,
                    stage.junction,
                    stage.outputs[0],
                    stage.name,
                )
            )
        else:
            tie = f"n_{designator.lower()}_tie"
            sections.append(Section(designator, package_designator, GROUND, tie, tie, None))
    caps: list[Part] = []
    packages: list[Part] = []
    for p in range(1, count + 1):
        packages.append(
            Part(
                f"U{p}",
                "opamp",
                PART_NUMBERS[(opamp, package)],
                (VCC, VEE),
                0.0,
                f"op-amp package {p}",
            )
        )
        caps.append(
            Part(
                f"C{2 * p - 1}",
                "capacitor",
                DECOUPLING,
                (VCC, GROUND),
                100e-9,
                f"decoupling U{p} vcc",
            )
        )
        caps.append(
            Part(
                f"C{2 * p}", "capacitor", DECOUPLING, (VEE, GROUND), 100e-9, f"decoupling U{p} vee"
            )
        )
    return tuple(sections), [*parts, *packages, *caps]
