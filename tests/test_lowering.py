"""The lowering for any controllable structure: wide spreads, polarity, both lowerings.

Structures come from the seeded generators of ``resolver_circuits.core.samples`` (paper-like
routings, measured moment arms, real matrices); no test depends on an unseeded draw. ngspice
checks of the same structures are in ``tests/test_circuit_spice.py``.
"""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest

from resolver_circuits import Structure
from resolver_circuits.circuit.budget import drop_limit_pct_fs, nominal_budget_pct_fs
from resolver_circuits.circuit.compile import Build, build
from resolver_circuits.circuit.documents import circuit_json
from resolver_circuits.circuit.ideal.nominal import evaluate_circuit
from resolver_circuits.circuit.model import Lowering, Role
from resolver_circuits.circuit.planning.bounds import bounds_of
from resolver_circuits.circuit.planning.plan import Plan
from resolver_circuits.circuit.planning.polarity import plan
from resolver_circuits.circuit.planning.signals import basis_of
from resolver_circuits.circuit.planning.sources import Source, SourceKind
from resolver_circuits.circuit.realisation.lower import design
from resolver_circuits.circuit.realisation.techniques import Technique, min_tension_bound_n
from resolver_circuits.circuit.realisation.values import nearest
from resolver_circuits.commands.artifacts import text_files
from resolver_circuits.core.ir import Rectified
from resolver_circuits.core.samples import SAMPLE_KINDS, seeded_structure
from resolver_circuits.errors import CircuitError
from resolver_circuits.spec import BUILTINS, Spec, builtin
from tests.conftest import sample_spec


def _ideal_error_n(result: Build, seed: int = 7, count: int = 3000) -> np.ndarray:
    """Largest |error| of each tendon force, N, of the ideal-parts circuit (zero bias)."""
    spec, circuit = result.request, result.circuit
    rng = np.random.default_rng(seed)
    tau = rng.uniform(-1.0, 1.0, (count, spec.structure.n_joints)) * np.array(spec.max_torque_nm)
    volts = evaluate_circuit(circuit, circuit.interface.input_volts(tau, np.zeros(count)))
    forces = np.column_stack(
        [volts[p.name] / p.volts_per_unit for p in circuit.interface.force_pins]
    )
    return np.asarray(np.abs(forces - result.resolver.tensions(tau)).max(axis=0))


def _assert_sound(result: Build) -> None:
    """Every op-amp is a node, an output or an inverter with a reason; the ideal-parts circuit
    matches the resolver to the nominal budget."""
    circuit, resolver = result.circuit, result.resolver
    summary = circuit.summary
    assert summary.opamps == len(resolver.nodes) + resolver.structure.n_tendons + len(
        summary.inverters
    )
    assert [name for name, _ in circuit.inverter_reasons] == [
        s.name for s in circuit.stages_of(Role.INVERTER)
    ]
    assert all(reason for _, reason in circuit.inverter_reasons)
    assert (
        result.nominal.max_pct_fs
        <= nominal_budget_pct_fs(result.circuit.options.error_goal_pct_fs) * 1.05
    )


FAST_SAMPLES = [(kind, 0, 3) for kind in SAMPLE_KINDS]
SLOW_SAMPLES = [
    (kind, seed, n) for kind in SAMPLE_KINDS for n in (2, 4, 6, 8) for seed in (2, 3, 4)
]


@pytest.mark.parametrize(("kind", "seed", "n"), FAST_SAMPLES)
def test_seeded_structures_build_soundly(kind: str, seed: int, n: int) -> None:
    _assert_sound(build(sample_spec(kind, seed, n)))


@pytest.mark.slow
@pytest.mark.parametrize(("kind", "seed", "n"), SLOW_SAMPLES)
def test_more_seeded_structures_build_soundly(kind: str, seed: int, n: int) -> None:
    _assert_sound(build(sample_spec(kind, seed, n)))


@pytest.mark.parametrize(("seed", "n"), [(0, 5), pytest.param(3, 8, marks=pytest.mark.slow)])
def test_real_matrices_that_had_no_polarity_plan_build(seed: int, n: int) -> None:
    """Real matrices (two decimals) of 5 and 8 joints used to end in 'no polarity plan feeds
    node x3'; every inverter the plan adds now says why."""
    result = build(sample_spec("real", seed, n))
    _assert_sound(result)
    assert result.circuit.summary.opamps <= 2 * n + 1 + len(result.circuit.summary.inverters)


def test_wide_spread_output_uses_a_t_network() -> None:
    result = build(sample_spec("moment-arms", 17, 3))
    uses = [u for u in result.circuit.techniques if u.technique is Technique.T_NETWORK]
    assert uses and result.circuit.summary.t_networks == len(uses)
    document = json.loads(circuit_json(result))
    tees = [i for s in document["stages"] for i in s["inputs"] if i.get("t_network")]
    assert len(tees) == len(uses)
    for tee in tees:  # R_eq = R1 + R2 + R1 R2 / R3, beyond the largest single resistor
        r1, r2, *shunt = (result.circuit.part(d).ohm for d in tee["resistors"])
        assert tee["ohm"] == pytest.approx(r1 + r2 + r1 * r2 / sum(shunt), rel=1e-5)
        assert tee["ohm"] > result.circuit.options.resistor_max_ohm
    assert all(p.ohm <= result.circuit.options.resistor_max_ohm for p in result.circuit.parts)
    _assert_sound(result)


def test_an_inverter_becomes_an_attenuation_stage_when_that_fits_the_range() -> None:
    result = build(sample_spec("real", 17, 2))
    (use,) = result.circuit.techniques
    assert use.technique is Technique.SCALED and use.stage == "INV_tau_q1"
    assert "attenuation stage" in use.detail and "lets F_f2, F_f3 fit" in use.detail
    assert result.circuit.summary.t_networks == 0
    _assert_sound(result)


def _plan_forces(the_plan: Plan, tau: np.ndarray, radii: tuple[float, ...]) -> np.ndarray:
    """Tendon forces of a plan evaluated exactly (weights as planned, no resistor values)."""
    values: dict[Source, np.ndarray] = {
        Source(SourceKind.TORQUE, j): tau[:, j] / r for j, r in enumerate(radii)
    }
    values[Source(SourceKind.BIAS, 0)] = np.zeros(len(tau))
    forces = {}
    for junction in the_plan.junctions:
        u = sum(w * values[s] for s, w in junction.inputs)
        u = np.asarray(u, dtype=float)
        if junction.role is Role.NODE:
            neg, pos = junction.outputs
            values[neg], values[pos] = -np.maximum(u, 0.0), np.maximum(-u, 0.0)
        elif junction.role is Role.OUTPUT:
            forces[junction.index] = -u
        else:
            values[junction.outputs[0]] = -u
    return np.column_stack([forces[i] for i in sorted(forces)])


def test_negligible_terms_are_dropped_with_their_bound() -> None:
    """Tendons f1 and f2 carry 5e-6 of the pretension of f3: their outputs hold terms far below
    the force pins' full scale. Those under the drop limit are left out, listed with a bound
    that the exact plans (before and after) respect."""
    spec = Spec(Structure([[-1, 1, 0], [-1, -1, 1e-5]]), max_torque_nm=(0.5, 0.5))
    result = build(spec)
    circuit = result.circuit
    assert circuit.dropped
    full_scale = circuit.interface.force_pins[0].full_scale
    per_tendon = [sum(d.tendon_bounds_n[i] for d in circuit.dropped) for i in range(3)]
    assert max(per_tendon) <= drop_limit_pct_fs(
        result.circuit.options.error_goal_pct_fs
    ) / 100 * full_scale * (1 + 1e-9)
    resolver, basis = result.resolver, basis_of(result.resolver)
    bounds = bounds_of(basis, np.array(spec.max_torque_nm))
    before, after = (
        plan(resolver, basis, bounds),
        design(resolver, spec.max_torque_nm, spec.circuit).plan,
    )
    tau = np.random.default_rng(5).uniform(-0.5, 0.5, (4000, 2))
    change = np.abs(_plan_forces(after, tau, (1.0, 1.0)) - _plan_forces(before, tau, (1.0, 1.0)))
    assert change.max() > 0.1 * max(per_tendon)  # the drops do something ...
    assert np.all(change.max(axis=0) <= np.array(per_tendon) * (1 + 1e-9))  # ... within bound
    bound = -min_tension_bound_n(circuit.dropped)
    assert bound == pytest.approx(max(per_tendon))
    document = json.loads(circuit_json(result))
    assert document["dropped_terms"]["min_tension_bound_n"] == pytest.approx(-bound, rel=1e-5)
    assert len(document["dropped_terms"]["terms"]) == len(circuit.dropped)
    markdown = text_files(result)["equations.md"]
    assert "Terms left out" in markdown and f"as low as {-bound:.3g} N" in markdown


def test_beyond_even_a_t_network_is_one_line() -> None:
    spec = Spec(Structure([[-1, 1, 0], [-1, -1, 2e-6]]), max_torque_nm=(0.5, 0.5))
    with pytest.raises(CircuitError, match=r"^stage F_f\d needs a \d+:1 .* T-network") as caught:
        build(spec)
    assert "\n" not in str(caught.value)


@pytest.mark.parametrize("name", BUILTINS)
def test_direct_lowering_is_the_literal_translation(name: str) -> None:
    spec = builtin(name)
    folded = build(spec)
    direct = build(spec, options=replace(spec.circuit, lowering="direct"))
    circuit, resolver = direct.circuit, direct.resolver
    assert circuit.lowering is Lowering.DIRECT and folded.circuit.lowering is Lowering.FOLDED
    names = {s.name for s in circuit.stages}
    used = {
        (t.signal.node, t.signal.polarity.value)
        for o in resolver.outputs
        for t in o.terms
        if isinstance(t.signal, Rectified)
    }
    for node in resolver.nodes:
        k = node.index + 1
        assert f"S{k}" in names  # a summer per node argument
        assert (f"P{k}" in names) == ((node.index, "+") in used)  # a rectifier per O+ used
        assert (f"M{k}" in names) == ((node.index, "-") in used)
    assert circuit.summary.opamps > folded.circuit.summary.opamps
    assert circuit.interface.pins == folded.circuit.interface.pins
    assert direct.nominal.max_pct_fs <= nominal_budget_pct_fs(
        direct.circuit.options.error_goal_pct_fs
    )
    np.testing.assert_array_less(
        _ideal_error_n(direct), 1e-4 * folded.circuit.interface.force_pins[0].full_scale
    )


def test_direct_lowering_forms_each_absolute_value_in_its_own_stage() -> None:
    spec = builtin("stanford-jpl")  # x3 = tau_q1/r_q1 + |x1| - |x2|
    direct = build(spec, options=replace(spec.circuit, lowering="direct")).circuit
    assert {"A1", "A2"} <= {s.name for s in direct.stages_of(Role.SUMMER)}
    assert direct.summary.summers == 3 + 2
    folded = build(spec).circuit
    assert folded.absolutes == (("X3", (0, 1)),)
    assert "u = x3 (|x1|, |x2| formed here)" in folded.stages[-5].equation


def test_equations_md_says_where_each_absolute_value_is_formed() -> None:
    markdown = text_files(build(builtin("fully-coupled")))["equations.md"]
    assert "Lowering: folded." in markdown
    assert "\\|x1\\| at the summing junction of X3" in markdown
    assert "\\|x2\\| at the summing junction of X3" in markdown


@pytest.mark.slow
@pytest.mark.parametrize("kind", SAMPLE_KINDS)  # one test each, so the workers share them
def test_twelve_joints_in_one_block_build(kind: str) -> None:
    _assert_sound(build(sample_spec(kind, 0, 12)))


@pytest.mark.slow
def test_a_hand_of_four_fingers_builds_as_one_circuit() -> None:
    fingers = [seeded_structure("moment-arms", seed, 4) for seed in range(4)]
    matrix = np.zeros((16, 20))
    for k, finger in enumerate(fingers):
        matrix[4 * k : 4 * k + 4, 5 * k : 5 * k + 5] = finger.as_array()
    hand = Structure(matrix.tolist(), name="hand")
    assert len(hand.blocks) == 4
    result = build(Spec(hand, max_torque_nm=(0.3,) * 16))
    _assert_sound(result)
    summary = result.circuit.summary
    assert summary.packages == -(-summary.opamps // 4)  # one circuit, packages shared
    assert summary.inverters.count("n_inv_delta") == 1  # one bias inverter for every finger


@pytest.mark.parametrize("series", ["E24", "E96", "E192"])
def test_series_lookup_agrees_with_eseries(series: str) -> None:
    import eseries

    rng = np.random.default_rng(7)
    for ohm in 10 ** rng.uniform(0.0, 7.0, 300):
        expected = float(eseries.find_nearest(getattr(eseries.ESeries, series), ohm))
        assert nearest(series, float(ohm)) == pytest.approx(expected, rel=1e-12)
