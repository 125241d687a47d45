"""The ngspice runner on hand-written subcircuits: DC grids, clipping, transients, failures.

These run in CI with Debian's ngspice installed; they never skip.
"""

from __future__ import annotations

import ast
import math
import os
import subprocess
import sys
from collections.abc import Iterator
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import resolver_circuits
from resolver_circuits.circuit.interface import Interface
from resolver_circuits.errors import CircuitError, NgspiceMissingError, SimulationError
from resolver_circuits.parts.opamps import OPAMP_NAMES
from resolver_circuits.spice.models import diode_model_text, preset
from resolver_circuits.spice.runner import (
    NgspiceSession,
    bandwidths,
    operating_points,
    transient,
)

pytestmark = pytest.mark.spice  # every test here runs ngspice (or its worker)


def interface(subckt: str, inputs: list[str], outputs: list[str], rails: float = 15.0) -> Interface:
    pins = [*inputs, *outputs, "vcc", "vee"] if rails else [*inputs, *outputs]
    volts = {"units": "V", "volts_per_unit": 1.0, "full_scale": 1.0}
    return Interface.from_document(
        {
            "subckt": subckt,
            "pins": pins,
            "inputs": {p: volts for p in inputs},
            "outputs": {p: volts for p in outputs},
            "supplies": {"vcc": rails, "vee": -rails} if rails else {},
        }
    )


def rectifier(model: str) -> str:
    """Inverting precision half-wave rectifier: neg = -max(x, 0), pos = max(-x, 0)."""
    opamp = preset(model)
    return "\n".join(
        [
            "* precision rectifier",
            opamp.subckt_text(),
            diode_model_text(),
            ".subckt rect x neg pos vcc vee",
            "r1 x s 10k",
            f"x1 0 s o vcc vee {opamp.name}",
            "d1 neg o d1n4148",
            "r2 neg s 10k",
            "d2 o pos d1n4148",
            "r3 pos s 10k",
            ".ends rect",
        ]
    )


def summer(model: str) -> str:
    """Inverting summer: out = -(x1 + 2 x2)."""
    opamp = preset(model)
    return "\n".join(
        [
            opamp.subckt_text(),
            ".subckt summer x1 x2 out vcc vee",
            "r1 x1 s 10k",
            "r2 x2 s 5k",
            "rf out s 10k",
            f"x1 0 s out vcc vee {opamp.name}",
            ".ends summer",
        ]
    )


RC = ".subckt rc x y\nr1 x y 1k\nc1 y 0 1u\n.ends rc\n"  # tau = 1 ms
NO_SOLUTION = """* 1.2 A into a sink of at most 0.5 A when 4.5 < x < 5.5: no operating point
.subckt ns x y
b_src 0 y i=0.2+(v(x)>4.5)*(v(x)<5.5)*1
b_sink y 0 i=0.5*tanh(v(y))
.ends ns
"""


@pytest.fixture(scope="module")
def session() -> Iterator[NgspiceSession]:
    with NgspiceSession(workers=2) as shared:
        yield shared


# Tolerances (volts). The off diode leaks IS = 2.7 nA through 10 kOhm: 27 uV on its output.
# ideal: A_ol = 1e7, so gain errors are ~1e-7 relative. opa2277: + Vos (10 uV) times the noise
# gain of 2 and I_B (0.5 nA) * 10 kOhm. tl07x: Vos = 3 mV times the noise gain of 2 = 6 mV.
RECTIFIER_TOLERANCE = {
    "ideal": (1e-4, 5e-5),
    "opa2277": (1e-4, 1e-4),
    "opa2140": (1e-4, 1e-4),
    "opa2192": (1e-4, 1e-4),  # Vos 5 uV
    "opa2197": (1e-4, 1e-4),  # Vos 25 uV x 2
    "tl07x": (1e-4, 6.5e-3),
}


@pytest.mark.parametrize("model", OPAMP_NAMES)
def test_rectifier_dc_grid_matches_max(model: str, session: NgspiceSession) -> None:
    x = np.random.default_rng(3).permutation(np.linspace(-10.0, 10.0, 801))
    out = operating_points(
        rectifier(model), interface("rect", ["x"], ["neg", "pos"]), {"x": x}, session=session
    )
    rtol, atol = RECTIFIER_TOLERANCE[model]
    np.testing.assert_allclose(-out["neg"], np.maximum(x, 0.0), rtol=rtol, atol=atol)
    np.testing.assert_allclose(out["pos"], np.maximum(-x, 0.0), rtol=rtol, atol=atol)


def test_summing_amplifier(session: NgspiceSession) -> None:
    rng = np.random.default_rng(4)
    x1, x2 = rng.uniform(-3.0, 3.0, (2, 2000))
    out = operating_points(
        summer("ideal"),
        interface("summer", ["x1", "x2"], ["out"]),
        {"x1": x1, "x2": x2},
        session=session,
    )["out"]
    np.testing.assert_allclose(out, -(x1 + 2.0 * x2), rtol=1e-6, atol=1e-6)


@pytest.mark.parametrize(("model", "rails"), [("ideal", 15.0), ("tl07x", 15.0), ("tl07x", 12.0)])
def test_over_range_input_clips_at_the_rails(
    model: str, rails: float, session: NgspiceSession
) -> None:
    x1 = np.linspace(-10.0, 10.0, 41)
    out = operating_points(
        summer(model),
        interface("summer", ["x1", "x2"], ["out"], rails),
        {"x1": x1, "x2": x1},
        session=session,
    )["out"]
    swing = rails - preset(model).headroom_high_v
    linear = np.abs(3.0 * x1) < swing - 1.0
    clipped = np.abs(3.0 * x1) > swing + 1.0
    # tl07x: Vos = 3 mV times the noise gain 1 + 10k/(10k || 5k) = 4 gives 12 mV
    np.testing.assert_allclose(
        out[linear], -3.0 * x1[linear], atol=4 * preset(model).offset_v + 1e-3
    )
    # the clamp holds the gain node within ~10 mV; the output drops I*Rout under load
    np.testing.assert_allclose(np.abs(out[clipped]), swing, atol=0.25)
    assert np.all(np.sign(out[clipped]) == -np.sign(x1[clipped]))
    assert np.all(np.abs(out) <= swing + 0.02)


def test_transient_rc_matches_the_analytic_response(session: NgspiceSession) -> None:
    tau, omega = 1e-3, 1e3  # omega * tau = 1
    time_s = np.linspace(0.0, 5e-3, 5001)
    t, out = transient(
        RC,
        interface("rc", ["x"], ["y"], rails=0.0),
        time_s,
        {"x": np.sin(omega * time_s)},
        t_stop_s=5e-3,
        max_step_s=5e-6,
        session=session,
    )
    w = omega * tau
    want = (np.sin(omega * t) - w * np.cos(omega * t) + w * np.exp(-t / tau)) / (1 + w * w)
    assert t[0] == 0.0 and t[-1] == pytest.approx(5e-3)
    np.testing.assert_allclose(out["y"], want, atol=2e-4)


def test_ac_bandwidth_of_an_rc(session: NgspiceSession) -> None:
    corner = bandwidths(
        RC, interface("rc", ["x"], ["y"], rails=0.0), {"x": 0.0}, "x", session=session
    )
    assert corner["y"] == pytest.approx(1.0 / (2.0 * math.pi * 1e-3), rel=1e-2)


def test_nonconvergence_is_reported_not_returned(session: NgspiceSession) -> None:
    iface = interface("ns", ["x"], ["y"], rails=0.0)
    x = np.arange(10.0)
    with pytest.raises(SimulationError, match=r"did not converge at 1 of 10 .*index 5"):
        operating_points(NO_SOLUTION, iface, {"x": x}, session=session)
    y = operating_points(NO_SOLUTION, iface, {"x": x}, session=session, allow_nonconvergence=True)
    assert np.isnan(y["y"][5]) and np.all(np.isfinite(np.delete(y["y"], 5)))
    np.testing.assert_allclose(np.delete(y["y"], 5), math.atanh(0.4), rtol=1e-6)


def test_garbage_netlist_raises_simulation_error(session: NgspiceSession) -> None:
    garbage = ".subckt rc x y\nr1 x y\nq1 x y\nfoo bar\n.ends rc\n"
    with pytest.raises(SimulationError, match="rejected the netlist"):
        operating_points(garbage, interface("rc", ["x"], ["y"], 0.0), {"x": [1.0]}, session=session)


def test_contract_violations_raise_circuit_error(session: NgspiceSession) -> None:
    iface = interface("rc", ["x"], ["y"], 0.0)
    with pytest.raises(CircuitError, match="expected exactly"):
        operating_points(RC, iface, {"z": [1.0]}, session=session)
    with pytest.raises(CircuitError, match="not allowed"):
        operating_points(RC + ".control\nshell ls\n.endc\n", iface, {"x": [1.0]}, session=session)
    with pytest.raises(CircuitError, match="does not define"):
        operating_points(RC, replace(iface, subckt="other"), {"x": [1.0]}, session=session)


def test_missing_library_names_the_install_command(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("NGSPICE_LIBRARY_PATH", "/nonexistent/libngspice.so.0")
    with pytest.raises(NgspiceMissingError, match="sudo apt-get install ngspice libngspice0"):
        operating_points(RC, interface("rc", ["x"], ["y"], 0.0), {"x": [1.0]}, workers=1)


def test_worker_crash_and_timeout_do_not_kill_the_caller(session: NgspiceSession) -> None:
    iface = interface("rc", ["x"], ["y"], 0.0)
    crash = ".subckt rc x y\nv1 y q dc 0 external\nr1 q 0 1k\nr2 x y 1k\n.ends rc\n"
    with pytest.raises(SimulationError, match="crashed"):
        operating_points(crash, iface, {"x": [1.0, 2.0]}, session=session)
    time_s = np.linspace(0.0, 1.0, 11)
    with NgspiceSession(timeout_s=0.5) as slow, pytest.raises(SimulationError, match="within"):
        transient(RC, iface, time_s, {"x": time_s}, 1.0, 1e-8, session=slow)
    y = operating_points(RC, iface, {"x": [1.0, 2.0]}, session=session)["y"]  # still works
    np.testing.assert_allclose(y, [1.0, 2.0], rtol=1e-9)


# A plain script that starts workers at module level, with no ``if __name__ == "__main__":``
# guard: workers started with multiprocessing's "spawn" re-imported it and died.
UNGUARDED_SCRIPT = """\
import numpy as np
from resolver_circuits.circuit.interface import Interface
from resolver_circuits.spice.runner import operating_points
NET = \"\"\"* test
.subckt amp a y vcc vee
r1 a y 1k
r2 y 0 1k
.ends amp
\"\"\"
VOLTS = {"units": "V", "volts_per_unit": 1.0, "full_scale": 1.0}
IFACE = Interface.from_document(
    {"subckt": "amp", "file": "x.cir", "pins": ["a", "y", "vcc", "vee"], "inputs": {"a": VOLTS},
     "outputs": {"y": VOLTS}, "supplies": {"vcc": 15.0, "vee": -15.0}})
print(operating_points(NET, IFACE, {"a": np.linspace(-1, 1, 5)})["y"].tolist())
"""


def test_a_script_without_a_main_guard_runs(tmp_path: Path) -> None:
    script = tmp_path / "unguarded.py"
    script.write_text(UNGUARDED_SCRIPT, encoding="ascii")
    root = str(Path(resolver_circuits.__file__).resolve().parents[1])
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([root, os.environ.get("PYTHONPATH", "")])}
    done = subprocess.run(
        [sys.executable, str(script)],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert "bootstrapping" not in done.stderr
    y = ast.literal_eval(done.stdout.strip().splitlines()[-1])
    np.testing.assert_allclose(y, [-0.5, -0.25, 0.0, 0.25, 0.5], rtol=1e-9, atol=1e-12)


def test_a_worker_dying_at_start_for_another_reason_is_not_missing_ngspice(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    (tmp_path / "PySpice").mkdir()
    (tmp_path / "PySpice" / "__init__.py").write_text('raise RuntimeError("broken PySpice")\n')
    monkeypatch.syspath_prepend(tmp_path)  # workers get our sys.path: they import this PySpice
    with pytest.raises(SimulationError, match="exited while starting") as info:
        operating_points(RC, interface("rc", ["x"], ["y"], 0.0), {"x": [1.0]}, workers=1)
    assert not isinstance(info.value, NgspiceMissingError)
    assert "RuntimeError: broken PySpice" in str(info.value)


def test_workers_are_replaced_after_max_jobs() -> None:
    iface = interface("rc", ["x"], ["y"], 0.0)
    with NgspiceSession(workers=2, max_jobs_per_worker=1) as session:
        for x in ([1.0, 2.0], [3.0], [4.0, 5.0, 6.0]):  # each call replaces both workers
            y = operating_points(RC, iface, {"x": x}, session=session, chunk_size=2)["y"]
            np.testing.assert_allclose(y, x, rtol=1e-9)
