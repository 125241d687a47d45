"""The bad-input battery: hostile names, encodings, numbers, files and options over every
subcommand. Each case runs in-process through ``main(argv)`` and must give exit 2, exactly one
line on stderr naming the problem, no traceback, and leave the output folder as it was.

No case reaches ngspice or a simulation: those entry points are replaced by a trap, so a
value that slipped through the checks fails the test instead of starting minutes of work.
The classes and their messages are listed in docs/usage.md ("Bad input").
"""

from __future__ import annotations

import random
from dataclasses import dataclass
from pathlib import Path

import pytest

from resolver_circuits.cli import main
from resolver_circuits.commands import build, compare, demo, replay, simulate, validate
from resolver_circuits.spice import session

ROOT = Path(__file__).resolve().parent.parent
SCENARIOS = ROOT / "resolver_circuits" / "scenarios"
NETLIST = ROOT / "netlists" / "one-dof.cir"
INTERFACE = ROOT / "netlists" / "one-dof.interface.json"
ONE_DOF = (
    'name = "pair"\njoints = ["q0"]\ntendons = ["f1", "f2"]\nstructure = [[-1, 1]]\n'
    "radii = [0.01]\nmax_torque = [0.05]\n"
)
LOG = "t_s,tau_q0\n0,0.01\n0.001,0.02\n0.002,0.0\n"


@dataclass(frozen=True)
class Case:
    """argv with ``{d}`` for the case folder, the files to write there, the expected text."""

    argv: tuple[str, ...]
    expected: str
    files: tuple[tuple[str, str | bytes], ...] = ()


def _spec(old: str, new: str) -> tuple[tuple[str, str], ...]:
    assert old in ONE_DOF
    return (("s.toml", ONE_DOF.replace(old, new)),)


def _scenario(old: str, new: str) -> tuple[tuple[str, str], ...]:
    text = (SCENARIOS / "finger2.toml").read_text(encoding="utf-8")
    assert old in text
    return (
        ("sc.toml", text.replace(old, new)),
        ("finger2.xml", (SCENARIOS / "finger2.xml").read_text(encoding="utf-8")),
    )


def _garbage(seed: int) -> bytes:
    return b"\xff" + random.Random(seed).randbytes(1999)


def _encoding_cases() -> list[tuple[str, Case]]:
    log = ("log.csv", LOG)
    runs = {
        "check": ("check", "{d}/bad"),
        "derive": ("derive", "{d}/bad"),
        "build": ("build", "{d}/bad", "-o", "{d}/out"),
        "validate": ("validate", "{d}/bad", "-o", "{d}/out"),
        "simulate": ("simulate", "{d}/bad", "-o", "{d}/out"),
        "import": ("import", "{d}/bad", "-o", "{d}/out/spec.toml"),
        "replay-log": ("replay", "one-dof", "{d}/bad", "-o", "{d}/out"),
        "replay-netlist": (
            "replay", "one-dof", "{d}/log.csv", "-o", "{d}/out",
            "--netlist", "{d}/bad", "--interface", str(INTERFACE),
        ),
        "codegen": ("codegen", "{d}/bad", "-o", "{d}/out"),
        "replay-interface": (
            "replay", "one-dof", "{d}/log.csv", "-o", "{d}/out",
            "--netlist", str(NETLIST), "--interface", "{d}/bad",
        ),
    }  # fmt: skip
    cases = []
    for seed in (11, 12, 13):
        for name, argv in runs.items():
            files = (("bad", _garbage(seed)), log)
            cases.append((f"encoding-{name}-{seed}", Case(argv, "is not UTF-8 text", files)))
    return cases


SPEC_CASES = {
    "name-500": _spec('"pair"', '"' + "a" * 500 + '"'),
    "name-amp": _spec('"pair"', '"A&B"'),
    "name-dots": _spec('"pair"', '"../x"'),
    "name-space": _spec('"pair"', '"a b"'),
    "name-empty": _spec('"pair"', '""'),
    "name-newline": _spec('"pair"', '"a\\nb"'),
    "name-unicode": _spec('"pair"', '"名前"'),
    "name-number": _spec('"pair"', "3"),
    "joint-quote": _spec('["q0"]', '["q\\"0"]'),
    "joint-control": _spec('["q0"]', '[".control"]'),
    "joint-long": _spec('["q0"]', '["q' + "0" * 200 + '"]'),
    "tendon-dup": _spec('["f1", "f2"]', '["f1", "F1"]'),
    "tendon-dollar": _spec('["f1", "f2"]', '["f$1", "f2"]'),
    "torque-tiny": _spec("[0.05]", "[1e-300]"),
    "torque-huge": _spec("[0.05]", "[1e300]"),
    "torque-nan": _spec("[0.05]", "[nan]"),
    "torque-inf": _spec("[0.05]", "[inf]"),
    "torque-neg": _spec("[0.05]", "[-0.05]"),
    "torque-zero": _spec("[0.05]", "[0]"),
    "torque-bool": _spec("[0.05]", "[true]"),
    "torque-text": _spec("[0.05]", '["big"]'),
    "torque-bigint": _spec("[0.05]", "[" + "9" * 400 + "]"),
    "radius-zero": _spec("[0.01]", "[0]"),
    "radius-nan": _spec("[0.01]", "[nan]"),
    "matrix-inf": _spec("[[-1, 1]]", "[[-1, inf]]"),
    "matrix-text": _spec("[[-1, 1]]", '[[-1, "1"]]'),
    "matrix-mixed": _spec("[[-1, 1]]", "[[1, 1]]"),
    "supply-huge": _spec("[0.05]\n", "[0.05]\n[circuit]\nsupply_v = 1e300\n"),
    "supply-zero": _spec("[0.05]\n", "[0.05]\n[circuit]\nsupply_v = 0\n"),
    "supply-nan": _spec("[0.05]\n", "[0.05]\n[circuit]\nsupply_v = nan\n"),
    "goal-neg": _spec("[0.05]\n", "[0.05]\n[circuit]\nerror_goal_pct_fs = -1\n"),
    "circuit-unknown": _spec("[0.05]\n", "[0.05]\n[circuit]\nsuply_v = 15\n"),
    "unknown-key": _spec("[0.05]\n", "[0.05]\nmax_torqe = 1\n"),
    "invalid-toml": (("s.toml", "name = \n"),),
    "empty-file": (("s.toml", ""),),
    "nul-bytes": (("s.toml", b'name = "x"\x00\n'),),
}
SPEC_EXPECTED = {
    "name-500": "at most 64",
    "name-amp": "not file-safe",
    "name-dots": "not file-safe",
    "name-space": "not file-safe",
    "name-empty": "not file-safe",
    "name-newline": "not file-safe",
    "name-unicode": "not file-safe",
    "name-number": "name must be a string",
    "joint-quote": "joint name",
    "joint-control": "joint name",
    "joint-long": "longer than 64",
    "tendon-dup": "used twice",
    "tendon-dollar": "tendon name",
    "torque-tiny": "max_torque[0] is 1e-300; expected a number in 1e-06..10000 N*m",
    "torque-huge": "max_torque[0] is 1e+300",
    "torque-nan": "max_torque[0] is nan",
    "torque-inf": "max_torque[0] is inf",
    "torque-neg": "max_torque[0] is -0.05",
    "torque-zero": "max_torque[0] is 0",
    "torque-bool": "max_torque[0] is True",
    "torque-text": "max_torque[0] is 'big'",
    "torque-bigint": "max_torque[0] is 999",
    "radius-zero": "radii[0] is 0",
    "radius-nan": "radii[0] is nan",
    "matrix-inf": "structure[0][1] is inf",
    "matrix-text": "structure[0][1] is '1'",
    "matrix-mixed": "",
    "supply-huge": "circuit.supply_v is 1e+300; expected a number in 1..100 V",
    "supply-zero": "circuit.supply_v is 0",
    "supply-nan": "circuit.supply_v is nan",
    "goal-neg": "circuit.error_goal_pct_fs is -1",
    "circuit-unknown": "suply_v",
    "unknown-key": "unknown key 'max_torqe'",
    "invalid-toml": "invalid TOML",
    "empty-file": "missing key",
    "nul-bytes": "NUL bytes",
}


def _spec_cases() -> list[tuple[str, Case]]:
    cases = []
    for name, files in SPEC_CASES.items():
        for command in ("check", "derive", "build"):
            argv = (command, "{d}/s.toml") + (("-o", "{d}/out") if command == "build" else ())
            cases.append((f"spec-{name}-{command}", Case(argv, SPEC_EXPECTED[name], files)))
    return cases


SCENARIO_CASES = {
    "t_stop-inf": ("t_stop_s = 1.0", "t_stop_s = inf", "simulation.t_stop_s is inf"),
    "t_stop-nan": ("t_stop_s = 1.0", "t_stop_s = nan", "simulation.t_stop_s is nan"),
    "t_stop-zero": ("t_stop_s = 1.0", "t_stop_s = 0", "simulation.t_stop_s is 0"),
    "t_stop-tiny": ("t_stop_s = 1.0", "t_stop_s = 1e-300", "simulation.t_stop_s is 1e-300"),
    "t_stop-huge": ("t_stop_s = 1.0", "t_stop_s = 1e6", "simulation.t_stop_s is 1000000.0"),
    "t_stop-text": ("t_stop_s = 1.0", 't_stop_s = "1"', "simulation.t_stop_s is '1'"),
    "rate-inf": ("rate_hz = 1000.0", "rate_hz = inf", "controller.rate_hz is inf"),
    "rate-tiny": ("rate_hz = 1000.0", "rate_hz = 1e-3", "controller.rate_hz is 0.001"),
    "rate-zero": ("rate_hz = 1000.0", "rate_hz = 0", "controller.rate_hz is 0"),
    "rate-huge": ("rate_hz = 1000.0", "rate_hz = 1e9", "controller.rate_hz is 1000000000.0"),
    "t_start-nan": ("t_start_s = 0.1", "t_start_s = nan", "reference.t_start_s is nan"),
    "t_start-neg": ("t_start_s = 0.1", "t_start_s = -1", "reference.t_start_s is -1"),
    "t_start-huge": ("t_start_s = 0.1", "t_start_s = 1e9", "reference.t_start_s is 1000000000.0"),
    "duration-zero": ("duration_s = 0.5", "duration_s = 0", "reference.duration_s is 0"),
    "duration-inf": ("duration_s = 0.5", "duration_s = inf", "reference.duration_s is inf"),
    "gain-neg": ("[100.0, 100.0]", "[100.0, -1.0]", "gains must be > 0"),
    "gain-nan": ("[100.0, 100.0]", "[100.0, nan]", "must be finite"),
    "plant-unknown": ('plant = "mjcf"', 'plant = "real"', "simulation.plant"),
    "mjcf-missing": ('mjcf = "finger2.xml"', 'mjcf = "nope.xml"', "existing MJCF file"),
    "name-bad": ('name = "finger2"', 'name = "Finger 2"', "name must match"),
    "kind-bad": ('kind = "quintic"', 'kind = "ramp"', "'step' or 'quintic'"),
}


def _scenario_cases() -> list[tuple[str, Case]]:
    cases = []
    for name, (old, new, expected) in SCENARIO_CASES.items():
        argv = ("simulate", "{d}/sc.toml", "-o", "{d}/out", "--no-circuit")
        cases.append((f"scenario-{name}", Case(argv, expected, _scenario(old, new))))
    return cases


def _option_cases() -> list[tuple[str, Case]]:
    build_o = ("build", "one-dof", "-o", "{d}/out")
    validate_o = ("validate", "one-dof", "-o", "{d}/out")
    sim = ("simulate", "finger2", "-o", "{d}/out", "--no-circuit")
    rep = ("replay", "one-dof", "{d}/log.csv", "-o", "{d}/out", "--opamp", "behavioral")
    log = (("log.csv", LOG),)
    raw: list[tuple[str, tuple[str, ...], str, tuple[tuple[str, str | bytes], ...]]] = []
    for base, label in ((build_o, "build"), (validate_o, "validate")):
        for option, value, expected in [
            ("--temperature", "1e9,2e9", "--temperature is 1000000000.0; expected a number in"),
            ("--temperature", "-300,0", "--temperature is -300.0; expected a number in -100..200"),
            ("--temperature", "nan,1", "--temperature is 'nan'"),
            ("--temperature", "85,-40", "inverted"),
            ("--temperature", "5", "expected MIN,MAX"),
            ("--jobs", "0", "--jobs is '0'"),
            ("--jobs", "100000", "--jobs is 100000"),
            ("--jobs", "two", "--jobs is 'two'"),
            ("--monte-carlo", "-5", "--monte-carlo is '-5'"),
            ("--monte-carlo", "1e9", "--monte-carlo is '1e9'"),
            ("--mc-points", "0", "--mc-points is '0'"),
            ("--mc-points", "1000000000", "--mc-points is '1000000000'"),
            ("--error-goal", "0", "--error-goal is '0'"),
            ("--error-goal", "nan", "--error-goal is 'nan'"),
            ("--error-goal", "-1", "--error-goal is '-1'"),
            ("--load-ohm", "0", "--load-ohm is '0'"),
            ("--bandwidth-hz", "-1", "--bandwidth-hz is '-1'"),
            ("--scheduler", "nonsense", "--scheduler is 'nonsense'"),
            ("--scheduler", "tcp://h:99999", "--scheduler is 'tcp://h:99999'"),
            ("--scheduler", "tcp://:1", "--scheduler is 'tcp://:1'"),
            ("--grade", "LM741", "LM741"),
            ("--resistors", "carbon", "carbon"),
            ("--resistor-max-ohm", "1M", "--resistor-max-ohm is '1M'"),
            ("--resistor-max-ohm", "5000", "--resistor-max-ohm is '5000'; expected more than"),
            ("--resistor-max-ohm", "1e8", "--resistor-max-ohm is '1e8'"),
            ("--distribution", "cauchy", "invalid choice: 'cauchy'"),
            ("--opamp", "ua741", "invalid choice: 'ua741'"),
        ]:
            raw.append((f"{label}{option}={value}", (*base, option, value), expected, ()))
    for value, expected in [
        ("A&B", "--revision 'A&B'"),
        ("<b>", "--revision '<b>'"),
        ("$x$", "--revision '$x$'"),
        ("a\nb", "--revision 'a\\nb'"),
        ("A" * 17, "--revision"),
    ]:
        raw.append((f"revision-{value[:4]}", (*build_o, "--revision", value), expected, ()))
    raw += [
        ("build-bom", (*build_o, "--bom-format", "jlc"), "invalid choice: 'jlc'", ()),
        ("validate-points0", (*validate_o, "--points", "0"), "--points is 0", ()),
        ("validate-points-neg", (*validate_o, "--points", "-5"), "--points is -5", ()),
        ("validate-points-x", (*validate_o, "--points", "x"), "invalid int value: 'x'", ()),
        ("validate-seed-x", (*validate_o, "--seed", "1.5"), "invalid int value", ()),
        ("demo-points0", ("demo", "-o", "{d}/out", "--points", "0"), "--points is 0", ()),
        ("demo-mc-neg", ("demo", "-o", "{d}/out", "--monte-carlo", "-5"), "is -5", ()),
        ("demo-mc-zero", ("demo", "-o", "{d}/out", "--monte-carlo", "0"), "is 0", ()),
        ("demo-mc-huge", ("demo", "-o", "{d}/out", "--monte-carlo", "1000000"), "is 1000000", ()),
        ("sim-t-stop-huge", (*sim, "--t-stop", "1e6"), "--t-stop is 1000000.0", ()),
        ("sim-t-stop-nan", (*sim, "--t-stop", "nan"), "--t-stop is nan", ()),
        ("sim-t-stop-inf", (*sim, "--t-stop", "inf"), "--t-stop is inf", ()),
        ("sim-t-stop-zero", (*sim, "--t-stop", "0"), "--t-stop is 0.0", ()),
        ("sim-t-stop-neg", (*sim, "--t-stop", "-1"), "--t-stop is -1.0", ()),
        ("sim-t-stop-short", (*sim, "--t-stop", "1e-5"), "plans 0 control periods", ()),
        ("sim-samples", (*sim, "--t-stop", "3000"), "plans 3000000 control periods", ()),
        ("sim-max-samples", (*sim, "--max-samples", "10"), "allowed 1..10", ()),
        ("sim-plant", (*sim, "--plant", "real"), "invalid choice: 'real'", ()),
        ("sim-both", (*sim, "--opamp", "tl07x"), "--no-circuit cannot be combined", ()),
        ("sim-unknown", ("simulate", "nope", "-o", "{d}/out"), "nope", ()),
        ("sim-structure", (*sim, "--structure", "one-dof"), "has 1 joints", ()),
        ("replay-bias-nan", (*rep, "--bias", "nan"), "--bias is nan", log),
        ("replay-bias-inf", (*rep, "--bias", "inf"), "--bias is inf", log),
        ("replay-bias-huge", (*rep, "--bias", "1e300"), "--bias is 1e+300", log),
        ("replay-bias-neg", (*rep, "--bias", "-1e300"), "--bias is -1e+300", log),
        ("replay-netlist-alone", (*rep[:5], "--netlist", str(NETLIST)), "--interface", log),
        ("import-torque", ("import", "{d}/x.xml", "-o", "{d}/s.toml", "--max-torque", "-5,4"),
         "max_torque", (("x.xml", (SCENARIOS / "finger2.xml").read_text()),)),
        ("import-torque-nan", ("import", "{d}/x.xml", "-o", "{d}/s.toml", "--max-torque", "nan"),
         "not a finite number", (("x.xml", (SCENARIOS / "finger2.xml").read_text()),)),
        ("import-qpos", ("import", "{d}/x.xml", "-o", "{d}/s.toml", "--qpos", "1,x"),
         "'x' is not a number", (("x.xml", (SCENARIOS / "finger2.xml").read_text()),)),
        ("import-tendons", ("import", "{d}/x.xml", "-o", "{d}/s.toml", "--tendons", "a,,b"),
         "empty name", (("x.xml", (SCENARIOS / "finger2.xml").read_text()),)),
        ("import-missing", ("import", "{d}/none.xml", "-o", "{d}/s.toml"), "no such file", ()),
    ]  # fmt: skip
    for command in ("derive", "check", "build", "validate", "simulate", "import", "replay"):
        raw.append((f"unknown-option-{command}", (command, "x", "--frobnicate"), "", ()))
    raw += [
        ("no-command", (), "required: command", ()),
        ("bad-command", ("frobnicate",), "invalid choice: 'frobnicate'", ()),
        ("build-no-o", ("build", "one-dof"), "required: -o/--output", ()),
        ("validate-no-o", ("validate", "one-dof"), "required: -o/--output", ()),
        ("replay-no-log", ("replay", "one-dof", "-o", "{d}/out"), "required: torques", ()),
        ("derive-format", ("derive", "one-dof", "--format", "html"), "invalid choice: 'html'", ()),
        ("derive-missing", ("derive", "utah"), "neither a spec file nor a built-in", ()),
        ("derive-directory", ("derive", "{d}"), "neither a spec file", ()),
        ("check-missing", ("check", "{d}/none.toml"), "neither a spec file nor a built-in", ()),
    ]
    return [(name, Case(argv, expected, files)) for name, argv, expected, files in raw]


TREES = {
    "deep": ("(" * 5000 + "1" + ",2)" * 5000, "nests 5000 deep"),
    "open": ("(1,2", "exactly two children, then ')'"),
    "bad-tendon": ("((1,2),(3,5))", "'5' is not a tendon"),
    "empty": ("", "tree is empty"),
    "twice": ("(((1,1),2),3)", "names a tendon twice"),
    "three": ("(1,2,3)", "exactly two children"),
    "trailing": ("((1,2),(3,4)))", "trailing text"),
    "char": ("((1;2),(3,4))", "exactly two children"),
    "symbol": ("((1,2),(3,4#))", "unexpected character"),
    "deep-names": ("(" * 40 + "f1" + ",f2)" * 40, "nests 40 deep"),
}


def _tree_cases() -> list[tuple[str, Case]]:
    return [
        (f"tree-{name}", Case(("derive", "stanford-jpl", "--tree", tree), expected))
        for name, (tree, expected) in TREES.items()
    ]


def _log_cases() -> list[tuple[str, Case]]:
    logs = {
        "empty": ("", "is empty"),
        "bom-only": ("\ufeff", "is empty"),
        "no-time": ("tau_q0\n0.01\n0.02\n", "no time column"),
        "no-joint": ("t_s,tau_q9\n0,1\n1,2\n", "no column for joint q0"),
        "nan-cell": ("t_s,tau_q0\n0,nan\n0.001,0\n", "every value must be finite"),
        "text-cell": ("t_s,tau_q0\n0,abc\n0.001,0\n", "'abc', not a number"),
        "time-back": ("t_s,tau_q0\n0,0\n0,0\n", "does not increase"),
        "short-row": ("t_s,tau_q0\n0\n0.001,0\n", "1 cells, the header has 2"),
        "one-sample": ("t_s,tau_q0\n0,0\n", "1 samples"),
        "neg-bias": ("t_s,tau_q0,bias_n\n0,0,-1\n0.001,0,0\n", "a bias is >= 0"),
    }
    cases = []
    for name, (text, expected) in logs.items():
        argv = ("replay", "one-dof", "{d}/log.csv", "-o", "{d}/out", "--opamp", "behavioral")
        cases.append((f"log-{name}", Case(argv, expected, (("log.csv", text),))))
    delta = ONE_DOF.replace('["q0"]', '["delta"]')
    argv = ("replay", "{d}/s.toml", "{d}/log.csv", "-o", "{d}/out", "--opamp", "behavioral")
    files = (("s.toml", delta), ("log.csv", "t_s,delta\n0,0\n0.001,0\n"))
    cases.append(("log-joint-named-delta", Case(argv, "both the torque of joint delta", files)))
    return cases


HOSTILE_CARDS = [
    ".control\nshell touch {d}/PWNED\n.endc",
    ".CONTROL\nshell touch {d}/PWNED\n.ENDC",
    "  .control",
    "\t.control",
    ".end\n.control\nshell touch {d}/PWNED\n.endc",
    ".exec",
    ".shell touch x",
    "shell touch {d}/PWNED",
    "source x.cir",
    ".options noinit",
    ".tran 1u 1m",
    ".include /nonexistent/file.sp",
    ".include self.sp",
    ".lib lib.sp nosection",
    '.model m filesource(file="/etc/passwd")',
    "R9 a b 1k\x0c.control",
]


def _netlist_cases() -> list[tuple[str, Case]]:
    cases = []
    board = NETLIST.read_text(encoding="utf-8")
    for k, card in enumerate(HOSTILE_CARDS):
        for where in ("top", "included"):
            inner = "* vendor model\n" + card + "\n"
            top = "* board\n" + (".include inner.sp\n" if where == "included" else inner) + board
            files = (
                ("board.cir", top), ("inner.sp", inner), ("self.sp", ".include self.sp\n"),
                ("lib.sp", ".lib other\n.endl\n"), ("log.csv", LOG),
            )  # fmt: skip
            argv = (
                "replay", "one-dof", "{d}/log.csv", "-o", "{d}/out",
                "--netlist", "{d}/board.cir", "--interface", str(INTERFACE),
            )  # fmt: skip
            cases.append((f"netlist-{k}-{where}", Case(argv, ": ", files)))
    return cases


def _codegen_cases() -> list[tuple[str, Case]]:
    """``codegen`` and ``compare``: names, types and chain numbers before any C is built."""
    gen = ("codegen", "one-dof", "-o", "{d}/out")
    cmp = ("compare", "one-dof", "-o", "{d}/out")
    raw = [
        ("codegen-type", (*gen, "--type", "q99"), "--type is 'q99'"),
        ("codegen-prefix-blank", (*gen, "--prefix", "a b"), "--prefix"),
        ("codegen-prefix-keyword", (*gen, "--prefix", "int"), "--prefix"),
        ("codegen-prefix-long", (*gen, "--prefix", "p" * 200), "--prefix"),
        ("codegen-tree", (*gen, "--tree", "(" * 3000 + "1" + ",2)" * 3000), "nests 3000"),
        ("codegen-spec", ("codegen", "utah", "-o", "{d}/out"), "neither a spec file"),
        ("compare-rate-inf", (*cmp, "--rate-hz", "inf"), "--rate-hz is inf"),
        ("compare-rate-huge", (*cmp, "--rate-hz", "1e300"), "--rate-hz is 1e+300"),
        ("compare-rate-text", (*cmp, "--rate-hz", "fast"), "--rate-hz is 'fast'"),
        ("compare-adc", (*cmp, "--adc-bits", "99"), "--adc-bits is 99"),
        ("compare-dac", (*cmp, "--dac-bits", "x"), "--dac-bits is 'x'"),
        ("compare-latency", (*cmp, "--latency-samples", "-1"), "--latency-samples is -1"),
        ("compare-type", (*cmp, "--type", "f128"), "--type is 'f128'"),
        ("compare-bias", (*cmp, "--bias", "nan"), "--bias is nan"),
    ]
    return [(name, Case(argv, expected)) for name, argv, expected in raw]


def _output_cases() -> list[tuple[str, Case]]:
    return [
        (f"output-file-{argv[0]}", Case(argv, "is a file, not a folder", (("f", "keep"),)))
        for argv in [
            ("build", "one-dof", "-o", "{d}/f"),
            ("validate", "one-dof", "-o", "{d}/f"),
            ("simulate", "finger2", "-o", "{d}/f"),
            ("replay", "one-dof", "{d}/log.csv", "-o", "{d}/f"),
            ("demo", "-o", "{d}/f/sub"),
            ("import", "{d}/x.xml", "-o", "{d}/f/spec.toml"),
            ("codegen", "one-dof", "-o", "{d}/f"),
            ("compare", "one-dof", "-o", "{d}/f"),
        ]
    ]


CASES = dict(
    _encoding_cases()
    + _spec_cases()
    + _scenario_cases()
    + _option_cases()
    + _tree_cases()
    + _log_cases()
    + _netlist_cases()
    + _codegen_cases()
    + _output_cases()
)


def test_the_battery_has_at_least_150_cases_over_every_subcommand() -> None:
    commands = {case.argv[0] for case in CASES.values() if case.argv}
    assert len(CASES) >= 150, len(CASES)
    assert commands >= {"derive", "check", "build", "validate", "demo", "simulate", "import",
                        "replay", "codegen", "compare"}  # fmt: skip


def _trap(*args: object, **kwargs: object) -> None:
    raise AssertionError("work started: the bad input was not refused at the door")


@pytest.fixture
def no_work(monkeypatch: pytest.MonkeyPatch) -> None:
    """Every entry point to ngspice or a long computation raises, so a missed check fails."""
    monkeypatch.setattr(session.NgspiceSession, "__init__", _trap)
    for module, names in (
        (build, ("choose_parts", "build")),
        (validate, ("choose_parts", "build", "validate")),
        (simulate, ("simulate",)),
        (replay, ("replay",)),
        (demo, ("choose_parts",)),
        (compare, ("DigitalChain", "board_side", "choose_parts")),
    ):
        for name in names:
            monkeypatch.setattr(module, name, _trap)


def _snapshot(folder: Path) -> dict[str, bytes]:
    return {
        str(p.relative_to(folder)): p.read_bytes() if p.is_file() else b"/"
        for p in sorted(folder.rglob("*"))
    }


@pytest.mark.parametrize("name", sorted(CASES))
def test_bad_input_is_one_line_exit_2_and_leaves_the_output_alone(
    name: str, tmp_path: Path, capsys: pytest.CaptureFixture[str], no_work: None
) -> None:
    case = CASES[name]
    folder = tmp_path / "case"
    folder.mkdir()
    for file_name, content in case.files:
        path = folder / file_name
        path.write_bytes(content.encode("utf-8") if isinstance(content, str) else content)
    out = folder / "out"
    out.mkdir()
    (out / "keep.txt").write_text("a file the user had")
    before = _snapshot(folder)
    argv = [a.replace("{d}", str(folder)) for a in case.argv]
    status = main(argv)
    err = capsys.readouterr().err.splitlines()
    assert status == 2, (status, err)
    assert len(err) == 1 and err[0].startswith("resolver-circuits: error: "), err
    assert "Traceback" not in err[0] and case.expected in err[0], err
    assert _snapshot(folder) == before
    assert not (folder / "PWNED").exists()


def test_an_mjcf_timestep_of_zero_is_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Found only when the mjcf plant steps (so outside the trapped battery)."""
    for name, text in _scenario("t_stop_s = 1.0", "t_stop_s = 0.002"):
        (tmp_path / name).write_text(text.replace('timestep="0.0001"', 'timestep="0"'))
    argv = ["simulate", str(tmp_path / "sc.toml"), "-o", str(tmp_path / "out"), "--no-circuit"]
    assert main(argv) == 2
    err = [line for line in capsys.readouterr().err.splitlines() if "error" in line]
    assert err == ["resolver-circuits: error: the MJCF timestep is 0.0; expected a number in "
                   "1e-09..1 s"]  # fmt: skip
    assert not (tmp_path / "out").exists()
