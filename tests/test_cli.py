"""The CLI in-process through ``main(argv)``: derive, check, and one-line errors (exit 2)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from resolver_circuits import builtin, derive
from resolver_circuits.cli import main
from resolver_circuits.spec import BUILTINS

FORMATS = ("text", "markdown", "latex", "json")

GOOD = """name = "pair"
joints = ["q1", "q2"]
tendons = ["f1", "f2", "f3"]
structure = [[-1, 1, 0], [-1, -1, 1]]
radii = [0.01, 0.02]
max_torque = [0.05, 0.05]
"""


def run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    status = main(argv)
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def write(tmp_path: Path, text: str, name: str = "spec.toml") -> str:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return str(path)


@pytest.mark.parametrize("name", BUILTINS)
@pytest.mark.parametrize("fmt", FORMATS)
def test_derive_builtin_in_every_format(
    name: str, fmt: str, capsys: pytest.CaptureFixture[str]
) -> None:
    status, out, err = run(["derive", name, "--format", fmt], capsys)
    assert (status, err) == (0, "")
    resolver = derive(builtin(name).structure)
    assert out == resolver.equations(fmt)
    if fmt == "json":
        document = json.loads(out)
        assert document["name"] == name
        assert document["tree"] == resolver.tree_text
        assert len(document["nodes"]) == builtin(name).structure.n_joints
        assert sorted(document["outputs"]) == sorted(builtin(name).structure.tendons)
    elif fmt == "text":
        assert out.splitlines()[0].endswith(f"tree {resolver.tree_text}")
    elif fmt == "markdown":
        assert out.startswith(f"### {name}\n")
    else:
        assert out.startswith("\\begin{align}") and out.rstrip().endswith("\\end{align}")


def test_derive_text_matches_the_paper_tree(capsys: pytest.CaptureFixture[str]) -> None:
    _, out, _ = run(["derive", "stanford-jpl"], capsys)
    lines = out.splitlines()
    assert lines[0] == "stanford-jpl: 3 joints, 4 tendons, tree ((f1,f2),(f3,f4))"
    assert "  x2 = tau_q2/r_q2 - tau_q3/r_q3" in lines
    assert "  f4 = O+(x2) + O+(x3)/2 + delta" in lines


def test_derive_inline_substitutes_node_arguments(capsys: pytest.CaptureFixture[str]) -> None:
    _, named, _ = run(["derive", "one-dof"], capsys)
    status, inline, _ = run(["derive", "one-dof", "--inline"], capsys)
    assert status == 0
    assert "x1 =" in named and "x1" not in inline
    assert "  f1 = O-(tau_q0/r_q0) + delta" in inline.splitlines()
    assert "  f2 = O+(tau_q0/r_q0) + delta" in inline.splitlines()


@pytest.mark.parametrize(
    "tree", ["(((1,2),3),4)", "(((f1,f2),f3),f4)", " ( ( 1 , 2 ) , ( 3 , 4 ) ) "]
)
def test_derive_forced_tree(tree: str, capsys: pytest.CaptureFixture[str]) -> None:
    status, out, err = run(["derive", "fully-coupled", "--tree", tree, "--format", "json"], capsys)
    assert (status, err) == (0, "")
    expected = derive(builtin("fully-coupled").structure, tree=tree).tree_text
    assert json.loads(out)["tree"] == expected
    assert expected != derive(builtin("fully-coupled").structure).tree_text


def test_derive_spec_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    status, out, err = run(["derive", write(tmp_path, GOOD)], capsys)
    assert (status, err) == (0, "")
    assert out.splitlines()[0] == "pair: 2 joints, 3 tendons, tree ((f1,f2),f3)"


@pytest.mark.parametrize("name", BUILTINS)
def test_check_builtin(name: str, capsys: pytest.CaptureFixture[str]) -> None:
    status, out, err = run(["check", name], capsys)
    assert (status, err) == (0, "")
    lines = out.splitlines()
    s = builtin(name).structure
    assert lines[0].startswith(f"{name}: {s.n_joints} joint")
    assert lines[-1] == "controllable: every joint torque can be produced with positive tensions"
    assert sum(line.startswith("  tau_") for line in lines) == s.n_joints


def test_check_reports_h_and_unit_torque_tensions(capsys: pytest.CaptureFixture[str]) -> None:
    _, out, _ = run(["check", "pseudo-triangular"], capsys)
    assert "h = [1/4, 1/4, 1/2, 1] (all > 0)" in out
    assert "smallest pretension share: f1 = 0.25 of the largest" in out
    # tau_q3 = 1 N*m with r = 0.01 m: f2 - f1 = 100 N, f3 = f1 + f2, f4 = f1 + f2 + f3.
    assert "  tau_q3 = 1: f1 0, f2 100, f3 100, f4 200" in out.splitlines()


def test_check_two_blocks(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    text = (
        'name = "hand"\nstructure = [[-1, 1, 0, 0], [0, 0, -1, 1]]\nradii = [0.01, 0.02]\n'
        "max_torque = 0.1\n"
    )
    status, out, _ = run(["check", write(tmp_path, text)], capsys)
    assert status == 0
    assert out.count("block joints") == 2
    assert "  tau_q2 = 1: f1 0, f2 0, f3 0, f4 50" in out.splitlines()


def _rows(n: int) -> str:
    rows = [[-1 if j == i else (1 if j == n else 0) for j in range(n + 1)] for i in range(n)]
    return f'name = "big"\nstructure = {rows}\nradii = {[0.01] * n}\nmax_torque = 0.05\n'


BAD_SPECS = {
    "broken TOML": ('name = "pair\n', ["invalid TOML"]),
    "missing key": (GOOD.replace("max_torque = [0.05, 0.05]\n", ""), ["missing key 'max_torque'"]),
    "entry too large": (
        GOOD.replace("[-1, -1, 1]]", "[-1, 1e300, 1]]"),
        ["structure[1][1] is 1e+300 in magnitude", "within 1e-06..1e+06"],
    ),
    "huge integer entry": (
        GOOD.replace("[-1, -1, 1]]", f"[-1, {10**400}, 1]]"),
        ["structure[1][1] is above 1e308 in magnitude"],
    ),
    "misspelled key": (GOOD.replace("max_torque", "max_torqe"), ["'max_torqe'", "'max_torque'?"]),
    "too few columns": (
        GOOD.replace("[[-1, 1, 0], [-1, -1, 1]]", "[[-1, 1], [-1, -1]]"),
        ["structure is 2 x 2", "need 3 tendon columns"],
    ),
    "ragged rows": (
        GOOD.replace("[[-1, 1, 0], [-1, -1, 1]]", "[[-1, 1, 0], [-1, -1]]"),
        ["structure rows have [2, 3] entries"],
    ),
    "matrix not a list": (
        GOOD.replace("[[-1, 1, 0], [-1, -1, 1]]", '"-1 1 0"'),
        ["structure must be a list of joint rows"],
    ),
    "wrong radii count": (GOOD.replace("[0.01, 0.02]", "[0.01]"), ["radii must be a list of 2"]),
    "wrong max_torque count": (
        GOOD.replace("[0.05, 0.05]", "[0.05, 0.05, 0.05]"),
        ["max_torque must be a list of 2 values"],
    ),
    "NaN entry": (GOOD.replace("[-1, -1, 1]]", "[-1, nan, 1]]"), ["structure[1][1] is nan"]),
    "inf entry": (GOOD.replace("[-1, -1, 1]]", "[-1, -inf, 1]]"), ["structure[1][1] is -inf"]),
    "NaN radius": (GOOD.replace("[0.01, 0.02]", "[0.01, nan]"), ["radii[1] is nan"]),
    "inf max_torque": (GOOD.replace("[0.05, 0.05]", "[inf, 0.05]"), ["max_torque[0] is inf"]),
    "string in matrix": (
        GOOD.replace("[-1, -1, 1]]", '[-1, "one", 1]]'),
        ["structure[1][1] is 'one'", "expected a number"],
    ),
    "boolean in matrix": (GOOD.replace("[-1, -1, 1]]", "[-1, true, 1]]"), ["structure[1][1]"]),
    "zero radius": (GOOD.replace("[0.01, 0.02]", "[0.01, 0]"), ["radii[1] is 0.0", "positive"]),
    "negative radius": (GOOD.replace("[0.01, 0.02]", "[-0.01, 0.02]"), ["radii[0] is -0.01"]),
    "joint name with a digit first": (
        GOOD.replace('"q1", "q2"', '"1q", "q2"'),
        ["joint name '1q' is invalid", "use a letter then letters, digits or '_'"],
    ),
    "tendon name with a dash": (GOOD.replace('"f1", "f2"', '"f-1", "f2"'), ["'f-1' is invalid"]),
    "duplicate names": (
        GOOD.replace('"f1", "f2", "f3"', '"f1", "f2", "f1"'),
        ["tendon name 'f1' is used twice", "unique"],
    ),
    "spec name not file-safe": (GOOD.replace('"pair"', '"../pair"'), ["not file-safe"]),
    "more than 40 joints": (_rows(41), ["41 joint rows", "at most 40"]),
    "mixed-sign null vector": (
        GOOD.replace("[[-1, 1, 0], [-1, -1, 1]]", "[[1, 1, 0], [0, 1, 1]]"),
        ["null vector [1, -1, 1] has mixed signs", "tendon f2 can never be pretensioned"],
    ),
    "dependent rows": (
        GOOD.replace("[[-1, 1, 0], [-1, -1, 1]]", "[[-1, 1, 1], [-2, 2, 2]]"),
        ["joint rows are dependent: q2 = 2*q1", "rank 1, need 2"],
    ),
    "dependent rows, sum": (
        GOOD.replace("[[-1, 1, 0], [-1, -1, 1]]", "[[-1, 1, 0, 0], [0, 0, -1, 1], [-1, 1, -1, 1]]")
        .replace("[0.01, 0.02]", "[0.01, 0.02, 0.03]")
        .replace("[0.05, 0.05]", "0.05")
        .replace('joints = ["q1", "q2"]\n', "")
        .replace('tendons = ["f1", "f2", "f3"]\n', ""),
        ["joint rows are dependent: q3 = q1 + q2;", "rank 2, need 3"],
    ),
    "unrouted tendon": (
        GOOD.replace("[[-1, 1, 0], [-1, -1, 1]]", "[[-1, 1, 0], [1, -1, 0]]"),
        ["tendon f3 crosses no joint", "route it or remove it"],
    ),
    "SPICE card after a newline": (
        GOOD.replace('"f1", "f2"', '"f1\\n.control", "f2"'),
        ["tendon name 'f1\\n.control' is invalid"],
    ),
    "SPICE card after a space": (
        GOOD.replace('"q1", "q2"', '"q1 .control shell rm", "q2"'),
        ["joint name 'q1 .control shell rm' is invalid"],
    ),
    "SPICE card in the spec name": (
        GOOD.replace('"pair"', '"pair\\n.control"'),
        ["name 'pair\\n.control' is not file-safe"],
    ),
    "unknown motors key": (
        GOOD + "[motors]\nspool_radius_m = 0.005\ngear_ratio = 10\nrotor_inertia_kg_m2 = 1e-7\n"
        "viscous_friction = 1e-6\n",
        ["unknown key 'viscous_friction'", "'viscous_friction_nm_s_per_rad'?"],
    ),
    "circuit not a table": (GOOD + "circuit = 5\n", ["[circuit] must be a table"]),
}


def assert_one_line_error(status: int, out: str, err: str, expected: list[str]) -> None:
    assert status == 2
    assert out == ""
    assert err.startswith("resolver-circuits: error: ")
    assert err.endswith("\n") and err.count("\n") == 1, err
    assert "Traceback" not in err
    for fragment in expected:
        assert fragment in err, (fragment, err)


@pytest.mark.parametrize("command", ["check", "derive"])
@pytest.mark.parametrize("case", sorted(BAD_SPECS))
def test_bad_spec_gives_one_line(
    case: str, command: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text, expected = BAD_SPECS[case]
    path = write(tmp_path, text)
    status, out, err = run([command, path], capsys)
    assert_one_line_error(status, out, err, [path, *expected])


def test_unknown_builtin(capsys: pytest.CaptureFixture[str]) -> None:
    status, out, err = run(["derive", "utah-mit"], capsys)
    assert_one_line_error(
        status, out, err, ["'utah-mit' is neither a spec file nor a built-in", "one-dof"]
    )


def test_unreadable_spec(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    folder = tmp_path / "folder.toml"
    folder.mkdir()
    status, out, err = run(["check", str(folder)], capsys)
    assert_one_line_error(status, out, err, ["neither a spec file nor a built-in"])


@pytest.mark.parametrize(
    ("tree", "expected"),
    [
        ("((1,2),(3,4)", "then ')'"),
        ("((1,2),3,4)", "exactly two children"),
        ("((1,1),(3,4))", "names a tendon twice"),
        ("((1,2),(3,5))", "'5' is not a tendon; use 1..4 or names f1, f2, f3, f4"),
        ("((1,2),3)", "tree must cover tendons f1, f2, f3, f4 exactly once"),
        ("((1,2),(3,4))!", "unexpected character"),
        ("", "tree is empty"),
        ("((1,2),", "ends early"),
        ("((f1,f2),(f3,g4))", "'g4' is not a tendon"),
    ],
)
def test_malformed_tree(tree: str, expected: str, capsys: pytest.CaptureFixture[str]) -> None:
    status, out, err = run(["derive", "stanford-jpl", "--tree", tree], capsys)
    assert_one_line_error(status, out, err, [expected])


def test_usage_errors_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["derive", "one-dof", "--format", "html"]) == 2
    err = capsys.readouterr().err.splitlines()
    assert err == [
        "resolver-circuits: error: derive: argument --format: invalid choice: 'html' (choose "
        "from 'text', 'markdown', 'latex', 'json') (see resolver-circuits derive --help)"
    ]


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["validate", "one-dof", "-o", "unused", "--temperature", "-40,85", "--mc-points", "-3"],
         "--mc-points is '-3'"),
        (["import", "missing.xml", "-o", "unused", "--max-torque", "-5,4"], "missing.xml"),
        (["validate", "one-dof", "-o", "unused", "--temperature", "-40"], "--temperature is '-40'"),
        (["build", "one-dof"], "build: the following arguments are required: -o/--output"),
        (["bogus"], "argument command: invalid choice: 'bogus'"),
        (["check", "one-dof", "--nope"], "unrecognized arguments: --nope"),
    ],
)  # fmt: skip
def test_negative_numbers_parse_and_usage_errors_are_one_line(
    argv: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """`--temperature -40,85` is a value, not an option; argparse errors are one line."""
    assert main(argv) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and message in err[0], err


@pytest.mark.parametrize("points", ["0", "-5"])
def test_validate_needs_a_positive_point_count(
    points: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out_dir = tmp_path / "out"
    status, out, err = run(["validate", "one-dof", "-o", str(out_dir), "--points", points], capsys)
    assert_one_line_error(
        status, out, err, [f"--points is {points}", "expected a number in 1..1e+06 points"]
    )
    assert not out_dir.exists()


def test_the_shared_parser_has_no_mutable_default_to_carry_between_calls() -> None:
    """``build_parser`` is built once per process, so a list or dict default that one call
    appended to would reach the next call."""
    import argparse

    from resolver_circuits.cli import build_parser

    parsers, visited, found = [build_parser()], 0, []
    while parsers:
        parser = parsers.pop()
        visited += 1
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                parsers.extend(action.choices.values())
            elif isinstance(action.default, list | dict | set):
                found.append(f"{parser.prog} {action.dest}")
    assert visited > 10 and not found, found  # every subcommand's parser was read
    first = build_parser().parse_args(["derive", "one-dof"])
    again = build_parser().parse_args(["derive", "one-dof"])
    assert vars(first) == vars(again)
