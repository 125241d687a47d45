"""``resolver-circuits compare``: one-line errors with no files, and one run in ngspice."""

from __future__ import annotations

import json
import math
import warnings
from pathlib import Path

import numpy as np
import pytest

from resolver_circuits.cli import main
from resolver_circuits.commands.chosen_parts import parts_record


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--type", "q7"], "--type is 'q7'; choose one of f32, f64, q31, q15"),
        (["--adc-bits", "1"], "--adc-bits is 1; expected a converter of 2..24 bits"),
        (["--dac-bits", "25"], "--dac-bits is 25; expected a converter of 2..24 bits"),
        (["--adc-bits", "twelve"], "--adc-bits is 'twelve'; expected an integer"),
        (["--rate-hz", "0"], "--rate-hz is 0.0; expected a number in 1..1e+06 Hz"),
        (["--rate-hz", "-10"], "--rate-hz is -10.0; expected a number in 1..1e+06 Hz"),
        (["--latency-samples", "-1"], "--latency-samples is -1; expected 0 or more samples"),
        (["--torques", "missing.csv"], "cannot read torque log 'missing.csv'"),
    ],
)
def test_bad_compare_options_are_one_line_exit_2_and_no_files(
    argv: list[str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out"
    assert main(["compare", "one-dof", "-o", str(out), *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
    assert not out.exists()


def test_compare_without_a_c_compiler_is_one_line_exit_2_and_no_files(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("PATH", str(tmp_path / "empty"))
    out = tmp_path / "out"
    assert main(["compare", "one-dof", "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert "no C compiler found" in err and err.count("\n") == 1
    assert not out.exists()


@pytest.mark.spice
@pytest.mark.slow
def test_compare_writes_the_report_and_answers(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    t = np.arange(201) * 5e-4
    log = tmp_path / "log.csv"
    rows = [f"{a:.6g},{0.045 * math.sin(2 * math.pi * 5 * a):.9g}" for a in t.tolist()]
    log.write_text("t_s,tau_q0\n" + "\n".join(rows) + "\n", encoding="utf-8")
    argv = ["compare", "one-dof", "-o", str(tmp_path / "out"), "--monte-carlo", "0"]
    assert main([*argv, "--bandwidth-hz", "100", "--no-progress", "--torques", str(log)]) == 0
    capsys.readouterr()
    out = tmp_path / "out"
    document = json.loads((out / "compare.json").read_text(encoding="utf-8"))
    assert set(document) >= {"board", "digital", "verdict", "goal_pct_fs", "bandwidth_hz"}
    digital, board = document["digital"], document["board"]
    assert digital["delay_s"] == pytest.approx(1.5e-4)
    assert 0 < digital["dc_worst_pct_fs"] < 0.25  # 12-bit converters meet the DC goal
    assert board["error_is"] == "nominal board" and board["sweep"]
    recorded = parts_record().entry("one-dof").parts  # the board build writes
    assert board["parts"] == f"{recorded.grade}, {recorded.resistors}"
    # at 10 kHz with one sample of latency the chain misses 0.25% FS long before 100 Hz
    assert digital["first_missed_hz"] is not None and digital["first_missed_hz"] < 100
    assert document["verdict"].startswith("build the analog board") is board["passes"]
    along = document["torque_log"]
    assert along["samples"] == 201 and along["source"] == "log.csv"
    # a 5 Hz sine: the board tracks it, the chain's 150 us delay costs about 2 pi f A delay
    assert 0 < along["board_max_error_pct_fs"] < along["digital_max_error_pct_fs"]
    assert (out / "report.md").read_text(encoding="utf-8").startswith("# one-dof")
    assert (out / "compare.svg").read_bytes().startswith(b"<?xml")


@pytest.mark.spice
def test_compare_honours_a_forced_grade(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["compare", "one-dof", "-o", str(tmp_path / "out"), "--monte-carlo", "0"]
    with warnings.catch_warnings():  # a figure without a sweep warns of nothing
        warnings.simplefilter("error")
        assert main([*argv, "--bandwidth-hz", "0", "--no-progress", "--grade", "TL074BC"]) == 0
    capsys.readouterr()
    document = json.loads((tmp_path / "out" / "compare.json").read_text(encoding="utf-8"))
    assert document["board"]["parts"].startswith("TL074BC, ")
