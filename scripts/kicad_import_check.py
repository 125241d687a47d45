#!/usr/bin/python3
"""Manual check, as a person importing the netlist would see it: KiCad's own pcbnew loads
every footprint of each ``.net`` from the installed libraries, puts every pad on its net,
saves the board and reads it back.

Run with Debian's Python, which has KiCad's ``pcbnew`` module (``apt-get install kicad``):

    /usr/bin/python3 scripts/kicad_import_check.py out/*.net

Per netlist it prints footprints, nets and pads, and the errors: a footprint not found, a pin
with no pad, a pad left on no net. Exit status 1 if any netlist has an error. Not run in CI
(the CI tests read the same library files from Python, see tests/test_kicad.py).
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import pcbnew

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from tests.sexpr import children, sexpr  # the checkout's reader (standard library only)

FOOTPRINTS = Path("/usr/share/kicad/footprints")


def _value(node: list, tag: str) -> str:
    found = children(node, tag)
    return found[0][1] if found and len(found[0]) > 1 else ""


def check(path: Path) -> list[str]:
    netlist = sexpr(path.read_text(encoding="utf-8"))
    board = pcbnew.BOARD()
    errors: list[str] = []
    footprints = {}
    for comp in children(children(netlist, "components")[0], "comp"):
        ref, fpid = _value(comp, "ref"), _value(comp, "footprint")
        lib, _, name = fpid.partition(":")
        fp = pcbnew.FootprintLoad(str(FOOTPRINTS / f"{lib}.pretty"), name)
        if fp is None:
            errors.append(f"{ref}: footprint {fpid} not found")
            continue
        fp.SetReference(ref)
        fp.SetValue(_value(comp, "value"))
        fp.SetFPID(pcbnew.LIB_ID(lib, name))
        board.Add(fp)
        footprints[ref] = fp
    pads = 0
    for net in children(children(netlist, "nets")[0], "net"):
        info = pcbnew.NETINFO_ITEM(board, _value(net, "name"))
        board.Add(info)
        for node in children(net, "node"):
            ref, pin = _value(node, "ref"), _value(node, "pin")
            found = (
                [p for p in footprints[ref].Pads() if p.GetNumber() == pin]
                if ref in footprints
                else []
            )
            if not found:
                errors.append(f"{ref} pin {pin}: no such pad")
            for pad in found:
                pad.SetNet(info)
                pads += 1
    with tempfile.TemporaryDirectory() as folder:
        saved = str(Path(folder) / "check.kicad_pcb")
        pcbnew.SaveBoard(saved, board)
        loaded = pcbnew.LoadBoard(saved)
        for fp in loaded.GetFootprints():
            for pad in fp.Pads():
                if pad.GetNumber() and pad.GetNetCode() <= 0:
                    errors.append(f"{fp.GetReference()} pad {pad.GetNumber()}: on no net")
        count = len(loaded.GetFootprints())
    print(
        f"{path.parent.name}/{path.name}: {count} footprints, {board.GetNetCount() - 1} nets, "
        f"{pads} pads on nets,"
        f" {len(errors)} errors"
    )
    for error in errors:
        print(f"  ERROR {error}")
    return errors


def main(paths: list[str]) -> int:
    failed = [p for p in paths if check(Path(p))]
    print(f"{len(paths) - len(failed)} of {len(paths)} netlists import cleanly")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
