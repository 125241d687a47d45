"""The DC solver in numpy behind the linear Monte Carlo: the netlist read back, one linear
circuit per conduction state and its sensitivities, and the board draws in bulk. Hand-sized
circuits with answers worked out here; the comparison with ngspice on a real board is in
tests/test_linear_mc.py."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from resolver_circuits.circuit.compile import build
from resolver_circuits.spec import builtin
from resolver_circuits.spice.flat import ElementKind, UnsupportedNetlist, flatten, number
from resolver_circuits.spice.mna import DcSystem, Derivative
from resolver_circuits.validation.board_streams import uniform_doubles
from resolver_circuits.validation.conduction import solved_errors
from resolver_circuits.validation.draws import BoardSetup
from resolver_circuits.validation.linear_mc import bench_model, board_draws
from resolver_circuits.validation.montecarlo import bench_of

# the precision rectifier of a node stage: -O+(u) at neg, +O-(u) at pos (R3 = R4 = R5)
RECTIFIER = """* test rectifier
.subckt rect inp neg pos
R3 inp sj 10000
R4 sj neg 10000
R5 sj pos 10000
D1 neg oa dd
D2 oa pos dd
XU1 0 sj oa amp
Cx sj 0 1e-12
.ends rect
.subckt amp inp inn out params: vos=0
vos ip inp dc {vos}
ggm 0 g ip inn 1
r1 g 0 1meg
eout out 0 g 0 1
.ends amp
.model dd d(is=1e-14 n=1 rs=0)
"""


def _system() -> DcSystem:
    return DcSystem(flatten(RECTIFIER, "rect"), {}, ["inp"], {}, {"neg": 1e5, "pos": 1e5})


def test_spice_numbers_and_the_flattened_instance() -> None:
    assert number("10k") == 1e4 and number("2.2meg") == 2.2e6 and number("-3.5e-9") == -3.5e-9
    flat = flatten(RECTIFIER, "RECT")
    kinds = [e.kind for e in flat.elements]
    assert kinds.count(ElementKind.DIODE) == 2 and ElementKind.RESISTOR in kinds
    assert len(flat.elements) == 9  # the capacitor is open at DC
    amp = {e.name: e for e in flat.elements if e.name.startswith("xu1.")}
    assert amp["xu1.ggm"].nets == ("0", "xu1.g", "xu1.ip", "sj")  # pins mapped, inner prefixed
    assert amp["xu1.vos"].value == 0.0


def test_an_element_outside_the_dc_subset_is_refused() -> None:
    behavioural = RECTIFIER.replace("ggm 0 g ip inn 1", "bgm 0 g i=tanh(v(ip)-v(inn))")
    with pytest.raises(UnsupportedNetlist, match="bgm"):
        flatten(behavioural, "rect")


def test_each_point_settles_in_the_conduction_state_its_sign_asks_for() -> None:
    system = _system()
    inputs = np.array([[1.0], [-1.0], [0.5], [-2.0]])
    x, on, done = system.solve(inputs)
    assert done.all()
    neg, pos = x[system.row("neg")], x[system.row("pos")]
    np.testing.assert_allclose(neg, [-1.0, 0.0, -0.5, 0.0], atol=1e-4)
    np.testing.assert_allclose(pos, [0.0, 1.0, 0.0, 2.0], atol=1e-4)
    names = [e.name for e in system.elements]
    d1, d2 = (system.diodes.index(names.index(n)) for n in ("d1", "d2"))
    np.testing.assert_array_equal(on[d1], [True, False, True, False])
    np.testing.assert_array_equal(on[d2], [False, True, False, True])


def test_sensitivities_are_the_derivatives_of_the_state_s_solution() -> None:
    system = _system()
    names = [e.name for e in system.elements]
    r4, vos = names.index("r4"), names.index("xu1.vos")
    # R4 = 10k (1 + p): d(neg)/dp = -u; an offset of the op-amp's + input moves the virtual
    # ground by the noise gain while D1 conducts: 1 + R4 / (R3 || (R5 + the 100k load on pos))
    derivatives = [Derivative(((r4, 1e4),)), Derivative(((vos, 1.0),))]
    inputs = np.array([[1.0]])
    _, on, _ = system.solve(inputs)
    found = system.sensitivities(
        inputs, on[:, 0], system.parameter_stamps(derivatives), [system.row("neg")]
    )
    noise_gain = 1.0 + 1e4 / (1.0 / (1.0 / 1e4 + 1.0 / 1.1e5))
    np.testing.assert_allclose(found.doutputs_v[:, 0, 0], [-1.0, noise_gain], rtol=1e-4)
    assert (found.margins_v >= 0).all()  # consistent: every diode on the side of its state


@pytest.mark.parametrize("seed", [0, 7, 2**40 + 3])
def test_bulk_uniform_doubles_are_numpys_per_board_streams(seed: int) -> None:
    indices = [0, 1, 2, 31, 4_096, 99_999]
    expected = [
        np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(k,))).random(7)
        for k in indices
    ]
    np.testing.assert_array_equal(uniform_doubles(seed, indices, 7), np.array(expected))


def test_each_board_takes_its_own_conduction_pattern_at_the_crossings() -> None:
    # drawn offsets move every crossing: the piecewise model must follow each board's own
    # patterns (solved exactly in numpy here; against ngspice in test_linear_mc)
    result = build(builtin("one-dof"))
    bench = bench_of(result, BoardSetup.of(result.circuit.options, (0.0, 70.0)), 40)
    found = bench_model(bench)
    assert found.method == "numpy" and found.model.crossings is not None
    temperature_c, values = board_draws(bench.params, bench.setup, 0, range(6))
    predicted = found.model.errors(values)
    nominal_only = replace(found.model, crossings=None).errors(values)
    for row in range(6):
        exact = solved_errors(bench, values[row], float(temperature_c[row]))
        np.testing.assert_allclose(predicted[row], exact, atol=1e-3)
    assert not np.array_equal(predicted, nominal_only)  # boards left the nominal patterns
