"""docs/usage.md and docs/theory.md run: every ```python block and ```console block of CLI calls.

The blocks run in document order in one namespace, in a fresh working folder:

- a ```toml block whose first line is a comment naming a file (``# two-link.toml``) is written
  to that file, so later blocks can load it;
- a ```python block is executed (blocks assert what they show);
- a ```console block holds ``$ resolver-circuits ARGS`` lines, each followed by the lines it
  prints (stdout, then stderr); each command runs in-process through ``cli.main(argv)`` and
  must print exactly those lines, with exit status 2 when they are an error and 0 otherwise.
"""

from __future__ import annotations

import re
import shlex
from dataclasses import dataclass
from pathlib import Path

import pytest

from resolver_circuits.cli import main

DOCS = Path(__file__).resolve().parent.parent / "docs"
FENCE = re.compile(r"^```(\w+)[^\n]*\n(.*?)^```\s*$", re.MULTILINE | re.DOTALL)
PROMPT = "$ resolver-circuits "
FILE_COMMENT = re.compile(r"#\s*([A-Za-z0-9_.-]+\.toml)\s*$")


@dataclass(frozen=True, slots=True)
class Block:
    language: str
    text: str
    line: int


def blocks(path: Path) -> list[Block]:
    text = path.read_text(encoding="utf-8")
    return [
        Block(m.group(1), m.group(2), text.count("\n", 0, m.start()) + 1)
        for m in FENCE.finditer(text)
    ]


def commands(text: str) -> list[tuple[list[str], list[str]]]:
    """(argv, expected output lines) for each ``$ resolver-circuits`` line of a console block."""
    found: list[tuple[list[str], list[str]]] = []
    for line in text.splitlines():
        if line.startswith("$ "):
            assert line.startswith(PROMPT), f"console command is not resolver-circuits: {line}"
            found.append((shlex.split(line[len(PROMPT) :]), []))
        else:
            assert found, "console block must start with '$ resolver-circuits ...'"
            found[-1][1].append(line)
    return found


def run_cli(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, list[str]]:
    status = main(argv)
    captured = capsys.readouterr()
    return status, (captured.out + captured.err).splitlines()


def test_parser_finds_fences() -> None:
    sample = "x\n```python\na = 1\n```\n\n```console\n$ resolver-circuits demo\nok\n```\n"
    path_blocks = [Block(m.group(1), m.group(2), 0) for m in FENCE.finditer(sample)]
    assert [(b.language, b.text) for b in path_blocks] == [
        ("python", "a = 1\n"),
        ("console", "$ resolver-circuits demo\nok\n"),
    ]
    assert commands("$ resolver-circuits check 'a b.toml'\nline 1\nline 2\n") == [
        (["check", "a b.toml"], ["line 1", "line 2"])
    ]


@pytest.mark.parametrize(
    ("page", "kinds", "at_least"),
    [("usage.md", {"python", "console", "toml"}, 8), ("theory.md", {"console", "toml"}, 7)],
)
def test_doc_runs(
    page: str,
    kinds: set[str],
    at_least: int,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.chdir(tmp_path)
    found = blocks(DOCS / page)
    assert kinds <= {b.language for b in found}
    namespace: dict[str, object] = {"__name__": "usage_md"}
    ran = 0
    for block in found:
        where = f"docs/{page} line {block.line}"
        if block.language == "toml":
            first = block.text.splitlines()[0]
            match = FILE_COMMENT.match(first)
            if match:
                (tmp_path / match.group(1)).write_text(block.text, encoding="utf-8")
        elif block.language == "python":
            exec(compile(block.text, where, "exec"), namespace)
            capsys.readouterr()
            ran += 1
        elif block.language == "console" and block.text.startswith(PROMPT):
            for argv, expected in commands(block.text):
                status, printed = run_cli(argv, capsys)
                error = bool(expected) and expected[0].startswith("resolver-circuits: error:")
                assert status == (2 if error else 0), (where, argv, printed)
                assert printed == expected, (where, argv)
                ran += 1
    assert ran >= at_least
