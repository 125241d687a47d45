"""Files of a ``simulate`` run: time-series CSV, ``summary.json``, the circuit-error figure.

Text builders are pure (fixed float formatting, sorted JSON keys, no timestamps); the writers
stage every file in a temporary folder next to the destination and move each into place with
``os.replace`` only when all of them were written, so a failure leaves nothing partial.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import tempfile
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import Any

import matplotlib
import numpy as np
from matplotlib.backends.backend_svg import FigureCanvasSVG
from matplotlib.figure import Figure

from resolver_circuits.dynamics.closed_loop import Trajectory
from resolver_circuits.dynamics.experiment import Experiment
from resolver_circuits.errors import ResolverCircuitsError
from resolver_circuits.transient_check import TransientCheck

RUN_STEMS = (("with_bias", "with-pretension"), ("without_bias", "without-pretension"))


class OutputFolderError(ResolverCircuitsError, OSError):
    """The output folder cannot be created or written."""


def _number(value: float) -> str:
    return f"{value:.10g}"


def trajectory_csv(run: Trajectory, tendons: tuple[str, ...]) -> str:
    """One row per control sample: time, theta, theta_d, error, tau_cm (per joint), commanded
    and actual tensions and motor torques (per tendon). SI units in the header."""
    joints = run.joints
    blocks: list[tuple[str, Any]] = [
        ("theta_rad", run.theta_rad),
        ("theta_d_rad", run.theta_desired_rad),
        ("error_rad", run.error_rad),
        ("tau_cm_nm", run.tau_cm_nm),
    ]
    tendon_blocks = [
        ("tension_cmd_n", run.tension_cmd_n),
        ("tension_actual_n", run.tension_actual_n),
        ("motor_torque_nm", run.motor_torque_nm),
    ]
    header = ["t_s"]
    header += [f"{label}_{j}" for label, _ in blocks for j in joints]
    header += [f"{label}_{t}" for label, _ in tendon_blocks for t in tendons]
    table = np.column_stack([run.t_s, *(a for _, a in blocks), *(a for _, a in tendon_blocks)])
    lines = [",".join(header)]
    lines += [",".join(_number(v) for v in row) for row in table.tolist()]
    return "\n".join(lines) + "\n"


def summary_json(summary: Mapping[str, Any]) -> str:
    """``summary.json`` text: sorted keys, two-space indent, floats as Python repr."""
    return json.dumps(summary, sort_keys=True, indent=2, allow_nan=False) + "\n"


def plot_transient_errors(check: TransientCheck, title: str) -> Figure:
    """Error of every circuit output over time (% FS), against the digital resolver."""
    fig = Figure(figsize=(8.0, 4.5))
    ax = fig.subplots()
    for error in check.errors:
        ax.plot(check.t_s, check.error_pct_fs(error.pin), linewidth=0.8, label=error.pin)
    ax.set_title(f"{title}; worst {check.max_error_pct_fs:.3g} % FS", fontsize=9)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("circuit - digital (% full scale)")
    ax.grid(True, linewidth=0.3)
    ax.legend(fontsize=7, loc="upper right", ncol=2)
    return fig


def _save_svg(fig: Figure, path: Path) -> None:
    with matplotlib.rc_context({"svg.hashsalt": "resolver-circuits", "svg.fonttype": "path"}):
        FigureCanvasSVG(fig)
        fig.savefig(path, format="svg", metadata={"Date": None})


@contextlib.contextmanager
def _staging(out_dir: Path) -> Iterator[Path]:
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
        stage = Path(tempfile.mkdtemp(prefix=".simulate-", dir=out_dir))
    except OSError as exc:
        raise OutputFolderError(
            f"cannot create output folder {str(out_dir)!r}: {exc.strerror}"
        ) from exc
    try:
        yield stage
    finally:
        shutil.rmtree(stage, ignore_errors=True)


def write_outputs(
    out_dir: str | Path,
    experiment: Experiment,
    tendons: tuple[str, ...],
    summary: Mapping[str, Any],
    check: TransientCheck | None = None,
) -> list[Path]:
    """Write CSVs, figures and ``summary.json`` into ``out_dir``, all or nothing.

    Returns:
        The written paths, sorted.

    Raises:
        OutputFolderError: the folder cannot be created or a file cannot be written.
    """
    from resolver_circuits.dynamics import plots

    out = Path(out_dir)
    name = experiment.scenario_name
    writers: list[tuple[str, Callable[[Path], Any]]] = [
        (f"{name}-{stem}.csv", _text(trajectory_csv(getattr(experiment, attr), tendons)))
        for attr, stem in RUN_STEMS
    ]
    writers.append(("summary.json", _text(summary_json(summary))))
    if check is not None:
        fig = plot_transient_errors(check, f"{name}: circuit vs digital resolver")
        writers.append((f"{name}-circuit-error.svg", lambda p: _save_svg(fig, p)))
    with _staging(out) as stage:
        try:
            staged = [p.name for p in plots.write_figures(experiment, stage)]
            for filename, write in writers:
                write(stage / filename)
            staged += [filename for filename, _ in writers]
            for filename in staged:
                os.replace(stage / filename, out / filename)
        except OSError as exc:
            raise OutputFolderError(f"cannot write into {str(out)!r}: {exc}") from exc
    return sorted(out / filename for filename in staged)


def _text(text: str) -> Callable[[Path], None]:
    def write(path: Path) -> None:
        path.write_text(text, encoding="utf-8")

    return write
