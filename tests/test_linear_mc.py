"""The linearised Monte Carlo: today's draws in bulk, the yield bound, chunking, the shared
sensitivities, and (in ngspice) the linear model against ngspice on drawn boards."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from resolver_circuits.circuit.compile import Build, build
from resolver_circuits.parts.opamps import find_grade
from resolver_circuits.spec import builtin
from resolver_circuits.validation.draws import BoardSetup, Distribution, draw_values
from resolver_circuits.validation.linear_mc import (
    FIRST_CHUNK_BOARDS,
    LinearModel,
    SharedWork,
    board_draws,
    chunk_plan,
    linear_monte_carlo,
    values_key,
)
from resolver_circuits.validation.linear_yield import confirm
from resolver_circuits.validation.montecarlo import Bench, bench_of, board_errors
from resolver_circuits.validation.sensitivity import Sensitivities, worst_case
from resolver_circuits.validation.yield_bound import (
    FUTILITY,
    allowed_failures,
    pass_chance,
    yield_lower_bound,
    yield_upper_bound,
)


def _built(name: str, grade: str, resistors: str = "thin-0.1-25") -> Build:
    family, chosen = find_grade(grade)
    spec = builtin(name)
    options = replace(
        spec.circuit, opamp=family.key, opamp_grade=chosen.name, resistor_family=resistors
    )
    return build(spec, options=options)


def _bench(
    grade: str,
    points: int = 40,
    distribution: Distribution = Distribution.UNIFORM,
    resistors: str = "thin-0.1-25",
) -> Bench:
    result = _built("one-dof", grade, resistors)
    setup = BoardSetup.of(result.circuit.options, (-10.0, 70.0), distribution)
    return bench_of(result, setup, points)


@pytest.mark.parametrize("distribution", list(Distribution))
def test_bulk_draws_are_the_draws_of_each_boards_own_seed(distribution: Distribution) -> None:
    bench = _bench("TL074BC", distribution=distribution)
    indices = [0, 1, 7, 30]
    temperature_c, values = board_draws(bench.params, bench.setup, 5, indices)
    children = np.random.SeedSequence(5).spawn(31)
    for row, index in enumerate(indices):
        t, v = draw_values(bench.params, bench.setup, np.random.default_rng(children[index]))
        assert temperature_c[row] == t
        np.testing.assert_array_equal(values[row], v)


def test_the_clopper_pearson_bound_and_the_failures_it_allows() -> None:
    # a clean sample of n shows (alpha/2)^(1/n): 200 boards 98.2%, too few for 99%
    np.testing.assert_allclose(yield_lower_bound(200, 200), 0.025 ** (1 / 200), rtol=1e-9)
    assert allowed_failures(200) == -1
    allowed = allowed_failures(100_000)
    assert yield_lower_bound(100_000 - allowed, 100_000) >= 0.99
    assert yield_lower_bound(100_000 - allowed - 1, 100_000) < 0.99
    assert 900 < allowed < 1000
    assert yield_lower_bound(980, 1000) < 0.98 < yield_upper_bound(980, 1000)


def _synthetic(bench: Bench, seed: int = 3) -> Sensitivities:
    """Made-up sensitivities of the bench's shape: the numpy side needs no ngspice."""
    rng = np.random.default_rng(seed)
    points, outputs = bench.reference_n.shape
    scale = np.array([1.0 / max(p.high, 1e-30) for p in bench.params])[:, None, None]
    slopes = rng.normal(0.0, 0.05, (len(bench.params), points, outputs)) * scale
    return Sensitivities(rng.normal(0.0, 0.01, (points, outputs)), slopes, len(bench.params) + 1)


def test_chunked_scores_are_each_boards_max_error_in_draw_order() -> None:
    bench = _bench("TL074BC")
    model = LinearModel.of(_synthetic(bench))
    mc = linear_monte_carlo(model, bench, 4_500, 2, goal_pct_fs=0.25)
    temperature_c, values = board_draws(bench.params, bench.setup, 2, range(4_500))
    errors = model.errors(values)
    # float32 products: the chunking may change the last digits, not more
    np.testing.assert_allclose(mc.max_error_pct_fs, np.abs(errors).max(axis=(1, 2)), rtol=1e-6)
    np.testing.assert_array_equal(mc.temperature_c, temperature_c)
    assert mc.draws == mc.planned == 4_500 and not mc.stopped_early


def test_a_hopeless_candidate_stops_after_its_first_chunk() -> None:
    bench = _bench("TL074BC")
    model = LinearModel.of(_synthetic(bench))
    mc = linear_monte_carlo(model, bench, 100_000, 0, goal_pct_fs=1e-3, stop_early=True)
    assert mc.stopped_early and mc.draws == FIRST_CHUNK_BOARDS and mc.yield_fraction < 0.5


def test_chunks_start_small_and_double_up_to_the_chunk_size() -> None:
    plan = chunk_plan(10_000, 2_000)
    assert plan[:5] == [(0, 250), (250, 500), (750, 1_000), (1_750, 2_000), (3_750, 2_000)]
    assert plan[-1] == (9_750, 250)  # the last chunk is cut at the count
    assert chunk_plan(100, 40) == [(0, 40), (40, 40), (80, 20)]


def test_a_run_stops_only_once_a_full_run_would_fail() -> None:
    allowed = allowed_failures(100_000)
    assert pass_chance(allowed + 1, 5_000, 100_000, allowed) == 0.0  # already out of reach
    assert pass_chance(allowed, 100_000, 100_000, allowed) == 1.0  # a full run, within
    # 1.25% failing over 20,000 boards: a full run would fail; 0.8% would pass
    assert (
        pass_chance(250, 20_000, 100_000, allowed)
        < FUTILITY
        < pass_chance(160, 20_000, 100_000, allowed)
    )
    # the 95% upper bound on the yield below 99% already means a chance below 2.5%
    assert yield_upper_bound(40_000 - 440, 40_000) < 0.99
    assert pass_chance(440, 40_000, 100_000, allowed) < FUTILITY


def test_candidates_share_sensitivities_exactly_when_their_values_agree() -> None:
    grades = _bench("TL074C"), _bench("TL074BC")
    other_family = _bench("OPA4140A")
    assert values_key(grades[0]) == values_key(grades[1])
    assert values_key(grades[0]) != values_key(other_family)
    shared = SharedWork()
    first = shared.of(grades[0])  # in numpy, per conduction state: no ngspice board
    assert shared.of(grades[1]) is first and len(shared.found) == 1
    assert first.method == "numpy" and shared.ngspice_boards == 0
    assert first.model.crossings is not None  # the points near a crossing, per pattern


@pytest.mark.spice
@pytest.mark.slow
def test_linear_model_predicts_ngspice_on_drawn_boards_and_confirms_a_precise_part() -> None:
    bench = _bench("OPA4277UA", points=60, resistors="thin-0.05-10")
    shared = SharedWork(jobs=2)
    found = shared.of(bench)
    assert found.method == "numpy" and found.critical_points > 0 and shared.ngspice_boards == 0
    model = found.model
    mc = linear_monte_carlo(model, bench, 2_000, 0, goal_pct_fs=0.25)
    temperature_c, values = board_draws(bench.params, bench.setup, 0, [0, 1, 2, 3])
    drawn = board_errors(bench, list(zip(values, temperature_c.tolist(), strict=True)))
    # every point, those near a crossing too (each board in the pattern it takes there)
    np.testing.assert_allclose(model.errors(values), np.stack(drawn), atol=2e-3)
    nominal = board_errors(bench, [(np.zeros(len(bench.params)), 25.0)])[0]
    far = np.setdiff1d(np.arange(len(nominal)), model.crossings.columns // nominal.shape[1])
    np.testing.assert_allclose(found.sensitivities.nominal_pct_fs[far], nominal[far], atol=1e-3)
    # the worst case and the Monte Carlo read the same sensitivities: no board beyond the bound
    bound = worst_case(bench, sensitivities=found.sensitivities).bound_pct_fs
    assert bound >= float(mc.max_error_pct_fs.max())
    check = confirm(bench, model, mc)
    assert len(check.indices) == 200 and check.indices[0] == int(np.argmax(mc.max_error_pct_fs))
    assert check.agrees, check.max_linearisation_error_pct_fs


@pytest.mark.slow
def test_a_dask_cluster_scores_the_same_boards() -> None:
    from distributed import LocalCluster

    bench = _bench("TL074BC")
    model = LinearModel.of(_synthetic(bench))
    local = linear_monte_carlo(model, bench, 4_100, 9, goal_pct_fs=0.25)
    cluster_options = {"n_workers": 1, "threads_per_worker": 1, "processes": False}
    with LocalCluster(**cluster_options, protocol="tcp://") as cluster:  # a tcp:// address
        remote = linear_monte_carlo(
            model, bench, 4_100, 9, goal_pct_fs=0.25, scheduler=cluster.scheduler_address
        )
    np.testing.assert_array_equal(local.max_error_pct_fs, remote.max_error_pct_fs)
    np.testing.assert_array_equal(local.temperature_c, remote.temperature_c)


@pytest.mark.spice
@pytest.mark.slow
def test_a_disagreeing_confirmation_falls_back_to_the_ngspice_monte_carlo(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from resolver_circuits.validation import linear_yield
    from resolver_circuits.validation.choose import Study, choose_parts
    from resolver_circuits.validation.linear_report import method_section

    monkeypatch.setattr(linear_yield, "AGREEMENT_PCT_FS", -1.0)  # no board can agree
    study = Study(20, 0, (0.0, 70.0), Distribution.UNIFORM, points=60, bandwidth_hz=0.0)
    choice = choose_parts(
        builtin("one-dof"),
        replace(study, linear_boards=3_000),
        opamp="opa2277",
        grade="OPA4277UA",
        resistors="thin-0.05-10",
    )
    trial = choice.best
    assert trial.linear is not None and trial.linear.fell_back
    assert trial.linear.linear.draws == 3_000 and trial.linear.confirmation is not None
    assert trial.monte_carlo is not None and trial.monte_carlo.draws == 20  # ngspice's
    assert trial.passed == trial.monte_carlo.passed
    assert method_section(trial)["fell_back_to_ngspice"] is True


def test_a_netlist_outside_the_dc_subset_takes_the_ngspice_sensitivities(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from resolver_circuits.spice.flat import UnsupportedNetlist
    from resolver_circuits.validation import linear_mc

    bench = _bench("TL074BC")

    def refuse(_: Bench) -> None:
        raise UnsupportedNetlist("element 'bgm' is outside the DC subset")

    measured = _synthetic(bench)
    monkeypatch.setattr(linear_mc, "conduction_model", refuse)
    monkeypatch.setattr(linear_mc, "measured_sensitivities", lambda *_: measured)
    shared = SharedWork()
    found = shared.of(bench)
    assert found.method == "ngspice" and found.sensitivities is measured
    assert found.model.crossings is None and shared.ngspice_boards == measured.boards
