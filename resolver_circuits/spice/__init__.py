"""The SPICE edge of the package: op-amp and diode models, and an ngspice runner.

``models`` holds pure functions returning model text; ``runner`` runs ngspice (through
PySpice's shared-library binding, in worker processes) on any subcircuit that honours the
netlist contract of DESIGN.md section 4, returning numpy arrays.
"""

from __future__ import annotations

from resolver_circuits.spice.models import PRESET_NAMES, OpAmpModel, diode_model_text, preset
from resolver_circuits.spice.runner import (
    NgspiceSession,
    bandwidths,
    operating_points,
    transient,
)

__all__ = [
    "PRESET_NAMES",
    "NgspiceSession",
    "OpAmpModel",
    "bandwidths",
    "diode_model_text",
    "operating_points",
    "preset",
    "transient",
]
