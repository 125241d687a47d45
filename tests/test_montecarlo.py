"""The Monte Carlo, the worst case and the part choice in ngspice; an independent testbench of
the built netlist through max_source_ohm with every section's own random offset."""

from __future__ import annotations

import csv
import json
import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from resolver_circuits.circuit.compile import Build, build
from resolver_circuits.cli import main
from resolver_circuits.parts.opamps import OPAMPS, find_grade
from resolver_circuits.spec import builtin
from resolver_circuits.spice.session import Job, NgspiceSession
from resolver_circuits.validation.draws import BoardSetup, Distribution
from resolver_circuits.validation.montecarlo import bench_of, drawn_board, monte_carlo
from resolver_circuits.validation.sensitivity import worst_case

pytestmark = pytest.mark.spice


def _built(name: str, grade: str) -> Build:
    family, chosen = find_grade(grade)
    spec = builtin(name)
    return build(spec, options=replace(spec.circuit, opamp=family.key, opamp_grade=chosen.name))


@pytest.mark.slow
def test_draws_are_seeded_per_draw_and_bounded_by_the_worst_case() -> None:
    result = _built("one-dof", "TL074BC")
    bench = bench_of(result, BoardSetup.of(result.circuit.options, (0.0, 70.0)), points=60)
    first = monte_carlo(bench, 6, 11, goal_pct_fs=0.25, jobs=2)
    again = monte_carlo(bench, 6, 11, goal_pct_fs=0.25, jobs=1)
    np.testing.assert_array_equal(first.max_error_pct_fs, again.max_error_pct_fs)
    assert len(set(first.temperature_c.tolist())) == 6
    worst = worst_case(bench)
    assert worst.bound_pct_fs >= float(first.max_error_pct_fs.max())
    assert worst.kinds[0].pct_fs >= worst.kinds[-1].pct_fs and worst.parts
    # the board handed to circuit-in-the-loop runs is draw 3 of the same seeds
    bundle = drawn_board(result, bench.setup, 11, 3)
    assert " vos=" in bundle.netlist and bundle.interface == result.circuit.interface


@pytest.mark.slow
def test_the_distribution_choice_moves_the_spread_as_expected() -> None:
    result = _built("one-dof", "TL074C")
    spreads = {}
    for distribution in Distribution:
        setup = BoardSetup.of(result.circuit.options, (0.0, 70.0), distribution)
        mc = monte_carlo(bench_of(result, setup, 80), 40, 0, goal_pct_fs=0.25)
        spreads[distribution] = mc.percentile(50)
    # a normal with the limit at 3 sigma puts most parts well inside it: a smaller median
    assert spreads[Distribution.NORMAL] < 0.8 * spreads[Distribution.UNIFORM]


@pytest.mark.slow
def test_a_dask_local_cluster_gives_the_local_numbers() -> None:
    from distributed import LocalCluster

    result = _built("one-dof", "OPA4140A")
    bench = bench_of(result, BoardSetup.of(result.circuit.options, (0.0, 70.0)), points=40)
    local = monte_carlo(bench, 4, 5, goal_pct_fs=0.25, jobs=1)
    cluster_options = {"n_workers": 1, "threads_per_worker": 1, "processes": False}
    with LocalCluster(**cluster_options, protocol="tcp://") as cluster:  # a tcp:// address
        remote = monte_carlo(bench, 4, 5, goal_pct_fs=0.25, scheduler=cluster.scheduler_address)
    np.testing.assert_array_equal(local.max_error_pct_fs, remote.max_error_pct_fs)
    np.testing.assert_array_equal(local.temperature_c, remote.temperature_c)


def _bom_grade(folder: Path) -> str:
    """The op-amp grade the BOM orders, from its manufacturer part number."""
    with (folder / "bom.csv").open(encoding="utf-8") as handle:
        row = next(r for r in csv.DictReader(handle) if r["Designators"].startswith("U"))
    return next(
        g.name for f in OPAMPS.values() for g in f.grades if row["MPN"] in (g.quad_mpn, g.dual_mpn)
    )


def _own_testbench(netlist: str, interface: dict, offsets: dict[str, float], volts: dict) -> str:  # type: ignore[type-arg]
    """A testbench written here, not by the package: the shipped netlist with each op-amp
    instance given its own offset, a resistor of max_source_ohm in front of every input."""

    def offset(match: re.Match[str]) -> str:
        return f"{match.group(0)} vos={offsets[match.group(1)]!r}"

    body = re.sub(r"^X(U\d+[A-D]) .*opamp_\w+$", offset, netlist, flags=re.MULTILINE)
    body = re.sub(r"^\.end\s*$", "", body, flags=re.MULTILINE | re.IGNORECASE)
    lines = ["* independent testbench", body, "vcc vcc 0 15", "vee vee 0 -15"]
    pins = []
    for pin in interface["pins"]:
        if pin in interface["inputs"]:
            ohm = interface["inputs"][pin]["max_source_ohm"]
            lines += [f"vs_{pin} s_{pin} 0 dc {volts[pin]!r}", f"rs_{pin} s_{pin} {pin} {ohm!r}"]
        pins.append(pin)
    lines.append(f"xdut {' '.join(pins)} {interface['subckt']}")
    lines.append(".end")
    return "\n".join(lines) + "\n"


@pytest.mark.slow
@pytest.mark.parametrize("name", ["one-dof", "fully-coupled"])
def test_independent_testbench_with_random_offsets_through_max_source_ohm(
    name: str, tmp_path: Path
) -> None:
    folder = tmp_path / name
    argv = ["build", name, "-o", str(folder), "--grade", "OPA4277UA", "--no-progress"]
    assert main(argv) == 0  # the grade forced: no part choice (its own tests are elsewhere)
    interface = json.loads((folder / "interface.json").read_text())
    netlist = (folder / f"{name}.cir").read_text()
    _, grade = find_grade(_bom_grade(folder))
    limit_v = grade.offset_v.worst
    assert limit_v is not None
    spec = builtin(name)
    resolver = build(spec).resolver
    rng = np.random.default_rng(2024)
    sections = re.findall(r"^X(U\d+[A-D]) ", netlist, flags=re.MULTILINE)
    torque_pins = [p for p in interface["pins"] if p.startswith("tau_")]  # the contract's order
    worst = 0.0
    with NgspiceSession(workers=2) as session:
        jobs, expected = [], []
        for _ in range(16):
            offsets = {s: float(rng.uniform(-limit_v, limit_v)) for s in sections}
            tau = rng.uniform(-1.0, 1.0, len(torque_pins)) * np.array(spec.max_torque_nm)
            bias = float(rng.uniform(0.0, 1.0))
            volts = {
                p: float(interface["inputs"][p]["volts_per_unit"] * t)
                for p, t in zip(torque_pins, tau, strict=True)
            }
            max_bias = interface["inputs"]["delta"]["full_scale"]
            volts["delta"] = float(interface["inputs"]["delta"]["volts_per_unit"] * bias * max_bias)
            forces = resolver.tensions(tau[None, :])[0] + bias * max_bias * spec.structure.h_array()
            outputs = [p for p in interface["pins"] if p.startswith("f_")]
            text = _own_testbench(netlist, interface, offsets, volts)
            jobs.append(Job(text, ("op",), tuple(outputs)))
            expected.append((outputs, forces))
        for result, (outputs, forces) in zip(session.run(jobs), expected, strict=True):
            assert result.failure is None, result.failure
            for k, pin in enumerate(outputs):
                scale = interface["outputs"][pin]
                measured = float(np.real(result.vectors[pin][0])) / scale["volts_per_unit"]
                worst = max(worst, abs(measured - forces[k]) / scale["full_scale"] * 100.0)
    assert 0.0 < worst <= 0.25, worst


@pytest.mark.slow
def test_validate_monte_carlo_writes_its_metrics_report_and_histogram(tmp_path: Path) -> None:
    out = tmp_path / "v"
    argv = ["validate", "one-dof", "-o", str(out), "--points", "200", "--monte-carlo", "20"]
    argv += ["--yield-method", "ngspice"]
    status = main([*argv, "--grade", "OPA4140A", "--mc-points", "80", "--no-progress"])
    metrics = json.loads((out / "metrics.json").read_text())
    mc = metrics["monte_carlo"]
    for key in ("draws", "yield", "p50_max_error_pct_fs", "p95_max_error_pct_fs"):
        assert key in mc
    assert mc["draws"] == 20 and mc["grade"] == "OPA4140A" and mc["temperature_c"] == [0.0, 70.0]
    assert mc["p50_max_error_pct_fs"] <= mc["p99_max_error_pct_fs"] <= mc["worst_max_error_pct_fs"]
    assert metrics["worst_case"]["bound_pct_fs"] >= mc["worst_max_error_pct_fs"]
    assert metrics["zero_crossings"]["runs"]
    report = (out / "report.md").read_text()
    assert "monte-carlo-histogram.svg" in report and (out / "monte-carlo-histogram.svg").is_file()
    assert status == (0 if metrics["passed"] else 1)
    assert mc["method"] == "ngspice" and mc["linear_boards"] == 0


@pytest.mark.slow
def test_validate_by_the_linear_model_reports_its_confirmation_in_ngspice(tmp_path: Path) -> None:
    out = tmp_path / "v"
    argv = ["validate", "one-dof", "-o", str(out), "--points", "100", "--monte-carlo", "20"]
    argv += ["--grade", "OPA4277UA", "--resistors", "thin-0.05-10", "--mc-points", "60"]
    status = main([*argv, "--linear-boards", "5000", "--dc-only", "--no-progress"])
    metrics = json.loads((out / "metrics.json").read_text())
    mc = metrics["monte_carlo"]
    assert mc["method"] == "linear" and mc["linear_boards"] == mc["draws"] == 5000
    assert mc["confirmed_boards"] == 200 and mc["missed_by_linear"] == 0
    # sensitivities per conduction state in numpy: no ngspice board, the crossings modelled
    assert mc["sensitivity_method"] == "numpy" and mc["sensitivity_boards"] == 0
    assert mc["crossing_points_per_state"] > 0
    # the limit is 0.02% FS; per conduction state the model does ten times better
    assert 0.0 <= mc["max_linearisation_error_pct_fs"] <= 0.002
    assert mc["max_linearisation_error_worst_boards_pct_fs"] <= mc["max_linearisation_error_pct_fs"]
    # 5,000 clean boards bound the yield at 99.93%: the 99% goal is met by the bound
    assert mc["yield"] == 1.0 and 0.999 < mc["yield_lower_95"] < 1.0
    assert metrics["worst_case"]["bound_pct_fs"] >= mc["worst_max_error_pct_fs"]
    report = (out / "report.md").read_text()
    assert "Yield method: linear" in report and "monte-carlo-linear-vs-ngspice.svg" in report
    assert b"<svg" in (out / "monte-carlo-linear-vs-ngspice.svg").read_bytes()
    assert status == 0
