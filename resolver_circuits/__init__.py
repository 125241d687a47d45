"""resolver-circuits: torque resolvers for tendon-driven manipulators, compiled to circuits.

Lee and Tsai's torque resolver turns n joint torques into n+1 positive tendon forces with a
cascade of summers and half-wave rectifiers. This package derives the resolver of any
controllable structure matrix and lowers it to an op-amp circuit.
"""

from __future__ import annotations

import resolver_circuits._blas  # noqa: F401 (before numpy: one BLAS thread by default)
from resolver_circuits.core.motors import Motors
from resolver_circuits.core.resolver import Resolver, derive
from resolver_circuits.core.structure import Structure
from resolver_circuits.errors import (
    CircuitError,
    InputError,
    NgspiceMissingError,
    ResolverCircuitsError,
    SimulationError,
    SpecError,
    StructureError,
)
from resolver_circuits.spec import Spec, builtin, load_spec, resolve_spec

__all__ = [
    "CircuitError",
    "InputError",
    "Motors",
    "NgspiceMissingError",
    "Resolver",
    "ResolverCircuitsError",
    "SimulationError",
    "Spec",
    "SpecError",
    "Structure",
    "StructureError",
    "builtin",
    "derive",
    "load_spec",
    "resolve_spec",
]
