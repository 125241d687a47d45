"""The package as a user installs it: a wheel in a fresh venv, used from another folder."""

from __future__ import annotations

import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def _run(args: list[str], cwd: Path) -> str:
    done = subprocess.run(args, cwd=cwd, capture_output=True, text=True, timeout=600, check=False)
    assert done.returncode == 0, f"{' '.join(args)} failed:\n{done.stdout}\n{done.stderr}"
    return done.stdout


@pytest.mark.slow
@pytest.mark.spice
def test_wheel_installs_and_runs_outside_the_checkout(tmp_path: Path) -> None:
    source = tmp_path / "source"
    source.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(ROOT / name, source / name)
    shutil.copytree(ROOT / "resolver_circuits", source / "resolver_circuits")
    wheels = tmp_path / "wheels"
    pip_wheel = ["wheel", "--no-deps", "--no-build-isolation", "-q", "-w", str(wheels), "."]
    _run([sys.executable, "-m", "pip", *pip_wheel], source)
    (wheel,) = wheels.glob("resolver_circuits-*.whl")
    venv = tmp_path / "venv"
    _run([sys.executable, "-m", "venv", "--without-pip", str(venv)], tmp_path)  # no ensurepip
    python = venv / "bin" / "python"
    install = ["--python", str(python), "install", "-q", "--no-deps", "--no-index", str(wheel)]
    _run([sys.executable, "-m", "pip", *install], tmp_path)
    # The dependencies come from this environment; the package itself only from the wheel.
    site = _run(
        [str(python), "-c", "import sysconfig; print(sysconfig.get_path('purelib'))"], tmp_path
    )
    (Path(site.strip()) / "deps.pth").write_text(sysconfig.get_path("purelib") + "\n")
    work = tmp_path / "elsewhere"
    work.mkdir()
    where = _run(
        [str(python), "-c", "import resolver_circuits; print(resolver_circuits.__file__)"], work
    )
    assert where.startswith(str(venv)), where
    cli = str(venv / "bin" / "resolver-circuits")
    _run([cli, "build", "stanford-jpl", "-o", "built", "--grade", "TL074BC"], work)
    assert (work / "built" / "stanford-jpl.cir").is_file()
    assert (work / "built" / "interface.json").is_file()
    assert (work / "built" / "stanford-jpl.kicad_sch").is_file()  # vendored symbols shipped
    _run([cli, "simulate", "paper-3dof", "-o", "sim", "--t-stop", "0.1"], work)
    summary = (work / "sim" / "summary.json").read_text()
    from resolver_circuits.commands.chosen_parts import parts_record  # the record is shipped

    label = parts_record().entry("scenario paper-3dof").parts.label
    assert f'"source": "{label}"' in summary
