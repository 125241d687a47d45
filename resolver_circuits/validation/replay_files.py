"""A replay's files: ``replay.json`` (the numbers), ``replay.csv`` (every sample) and
``replay.svg`` (the figure of ``validation.loop_figures``)."""

from __future__ import annotations

from typing import Any

import numpy as np

from resolver_circuits.circuit.interface import FORCE_PREFIX
from resolver_circuits.figures import svg_bytes
from resolver_circuits.jsontext import json_text
from resolver_circuits.validation.loop_figures import plot_replay
from resolver_circuits.validation.replay import Moment, Replay

#: Rows per block of ``replay.csv`` (blocks keep the peak memory small).
CSV_BLOCK = 5000


def replay_files(result: Replay) -> dict[str, str | bytes]:
    """``replay.json``, ``replay.csv`` and ``replay.svg``."""
    return {
        "replay.json": replay_json(result),
        "replay.csv": replay_csv(result),
        "replay.svg": svg_bytes(plot_replay(result)),
    }


def replay_json(result: Replay) -> str:
    """``replay.json``: sorted keys; ``runtime_s`` is the only field that changes."""
    return json_text(_document(result))


def replay_csv(result: Replay) -> str:
    """``replay.csv``: time, circuit and digital forces (N) and the error (% FS) per tendon."""
    tendons = [p.name.removeprefix(FORCE_PREFIX) for p in result.pins]
    header = ["t_s"]
    header += [f"circuit_n_{t}" for t in tendons] + [f"digital_n_{t}" for t in tendons]
    header += [f"error_pct_fs_{t}" for t in tendons]
    table = np.column_stack([result.log.t_s, result.circuit_n, result.digital_n, result.error_pct])
    pieces = [",".join(header) + "\n"]
    for start in range(0, len(table), CSV_BLOCK):  # blocks keep the peak memory small
        block = table[start : start + CSV_BLOCK].tolist()
        pieces.append("".join(",".join(f"{v:.10g}" for v in row) + "\n" for row in block))
    return "".join(pieces)


def _document(result: Replay) -> dict[str, Any]:
    outputs = {
        p.name: {
            "full_scale_N": p.full_scale,
            "max_error_pct_fs": float(np.max(np.abs(result.error_pct[:, i]))),
            "rms_error_pct_fs": float(np.sqrt(np.mean(result.error_pct[:, i] ** 2))),
        }
        for i, p in enumerate(result.pins)
    }
    return {
        "spec": result.spec_name,
        "circuit": result.label,
        "log": result.log.source,
        "columns": list(result.log.columns),
        "samples": len(result.log.t_s),
        "t_start_s": float(result.log.t_s[0]),
        "t_stop_s": float(result.log.t_s[-1]),
        "max_error_pct_fs": result.max_error_pct_fs,
        "rms_error_pct_fs": result.rms_error_pct_fs,
        "outputs": outputs,
        "worst": [_moment_document(m) for m in result.worst()],
        "segments": result.segments,
        "spice_points": result.spice_points,
        "runtime_s": round(result.runtime_s, 3),
    }


def _moment_document(moment: Moment) -> dict[str, float | str]:
    """A worst moment as a JSON object."""
    return {
        "t_s": moment.t_s,
        "pin": moment.pin,
        "error_pct_fs": moment.error_pct_fs,
        "circuit_N": moment.circuit_N,
        "digital_N": moment.digital_N,
    }
