"""Run by KiCad's own Python (``/usr/bin/python3 -P pcbnew_script.py PLAN OUT``), never
imported by the package: builds the board of a plan (JSON, written by ``hardware.pcb.pcb_plan``)
with pcbnew, fills the zones, saves ``board.kicad_pcb``, writes KiCad's DRC report, the
Gerbers, the Excellon drill, the placement file and SVG renders, and ``result.txt`` (one
``name count`` line per DRC figure)."""

import json
import re
import sys
import uuid
from pathlib import Path

try:
    import pcbnew
except ImportError:  # imported outside KiCad's Python (the package's own structure checks)
    pcbnew = None

MM = 1_000_000
LIBS = "/usr/share/kicad/footprints"


def point(x, y):
    return pcbnew.wxPoint(round(x * MM), round(y * MM))


def net_of(board, nets, name):
    if name not in nets:
        item = pcbnew.NETINFO_ITEM(board, name)
        board.Add(item)
        nets[name] = item
    return nets[name]


def add_footprints(board, plan, nets):
    for f in plan["footprints"]:
        lib, name = f["lib"].split(":", 1)
        fp = pcbnew.FootprintLoad(f"{plan['libs']}/{lib}.pretty", name)
        fp.SetReference(f["ref"])
        fp.SetValue(f["value"])
        fp.SetPosition(point(f["x"], f["y"]))
        fp.SetOrientationDegrees(f["rotation"])
        ref = fp.Reference()
        if f["lib"].startswith("MountingHole:"):
            ref.SetVisible(False)  # "H1" at the board's corner: clipped, not needed
        # 0.8 mm text, 0.15 mm stroke: a common fab minimum, still readable; less overlap
        ref.SetTextSize(pcbnew.wxSize(int(0.8 * MM), int(0.8 * MM)))
        ref.SetTextThickness(int(0.15 * MM))
        if "ref_at" in f:  # beside the part, clear of other designators and pads
            ref.SetPosition(point(*f["ref_at"]))
        board.Add(fp)
        for pad in fp.Pads():
            net = f["pads"].get(pad.GetNumber())
            if net is not None:
                pad.SetNet(net_of(board, nets, net))


def add_outline(board, plan):
    x0, y0, x1, y1 = plan["outline"]
    corners = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
    for a, b in zip(corners, corners[1:] + corners[:1], strict=False):
        s = pcbnew.PCB_SHAPE(board)
        s.SetShape(pcbnew.SHAPE_T_SEGMENT)
        s.SetStart(point(*a))
        s.SetEnd(point(*b))
        s.SetLayer(pcbnew.Edge_Cuts)
        s.SetWidth(int(0.1 * MM))
        board.Add(s)


def add_copper(board, plan, nets):
    layers = [pcbnew.F_Cu, pcbnew.B_Cu]
    for net, layer, x0, y0, x1, y1, width in plan["tracks"]:
        t = pcbnew.PCB_TRACK(board)
        t.SetStart(point(x0, y0))
        t.SetEnd(point(x1, y1))
        t.SetWidth(round(width * MM))
        t.SetLayer(layers[layer])
        t.SetNet(net_of(board, nets, net))
        board.Add(t)
    for net, x, y in plan["vias"]:
        v = pcbnew.PCB_VIA(board)
        v.SetPosition(point(x, y))
        v.SetWidth(round(plan["via"][0] * MM))
        v.SetDrill(round(plan["via"][1] * MM))
        v.SetNet(net_of(board, nets, net))
        board.Add(v)


def add_zones(board, plan, nets):
    x0, y0, x1, y1 = plan["outline"]
    by_name = {
        "F.Cu": pcbnew.F_Cu,
        "B.Cu": pcbnew.B_Cu,
        "In1.Cu": pcbnew.In1_Cu,
        "In2.Cu": pcbnew.In2_Cu,
    }
    for layer in plan["zones"]:
        z = pcbnew.ZONE(board)
        z.SetLayer(by_name[layer])
        z.SetNet(net_of(board, nets, plan["plane"]))
        outline = z.Outline()
        outline.NewOutline()
        for x, y in [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]:
            outline.Append(round(x * MM), round(y * MM))
        z.SetLocalClearance(int(plan["zone_clearance"] * MM))
        z.SetMinThickness(int(0.25 * MM))
        z.SetPadConnection(pcbnew.ZONE_CONNECTION_THERMAL)
        board.Add(z)


def net_classes(board, plan):
    ds = board.GetDesignSettings()
    classes = ds.GetNetClasses()
    default = classes.GetDefault()
    default.SetTrackWidth(int(plan["track"] * MM))
    default.SetClearance(int(plan["clearance"] * MM))
    default.SetViaDiameter(int(plan["via"][0] * MM))
    default.SetViaDrill(int(plan["via"][1] * MM))
    power = pcbnew.NETCLASSPTR("Power")
    power.SetTrackWidth(int(plan["power_track"] * MM))
    power.SetClearance(int(plan["clearance"] * MM))
    power.SetViaDiameter(int(plan["via"][0] * MM))
    power.SetViaDrill(int(plan["via"][1] * MM))
    for name in plan["power_nets"]:
        power.NetNames().insert(name)
    classes.Add(power)
    ds.m_MinThroughDrill = int(0.3 * MM)
    board.SynchronizeNetsAndNetClasses()


def build(plan):
    board = pcbnew.NewBoard("board.kicad_pcb")
    board.SetCopperLayerCount(plan["layers"])
    nets = {}
    net_classes(board, plan)
    add_footprints(board, plan, nets)
    add_outline(board, plan)
    add_copper(board, plan, nets)
    add_zones(board, plan, nets)
    board.BuildListOfNets()
    net_classes(board, plan)
    pcbnew.ZONE_FILLER(board).Fill(board.Zones())
    return board


def drc(path, out):
    board = pcbnew.LoadBoard(str(path))
    report = out / "drc.rpt"
    pcbnew.WriteDRCReport(board, str(report), pcbnew.EDA_UNITS_MILLIMETRES, True)
    text = report.read_text()
    unconnected = re.search(r"Found (\d+) unconnected", text)
    return {
        "drc_errors": text.count("Severity: error"),
        "drc_warnings": text.count("Severity: warning"),
        "unconnected": int(unconnected.group(1)) if unconnected else -1,
    }


UUID = re.compile(r"[0-9a-f]{8}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{12}")


def normal_form(text):
    """The saved board with its top-level items in a fixed order (KiCad saves them in the
    order of their random UUIDs) and the UUIDs numbered in order of appearance."""
    lines = text.split("\n")
    head, blocks, tail = [], [], []
    depth = 0
    for line in lines:
        start = depth
        depth += _balance(line)
        if start == 1 and _item(line):
            blocks.append([line])
        elif blocks and not tail and not line.strip():
            continue
        elif blocks and not tail and start > 1:
            blocks[-1].append(line)
        elif blocks:
            tail.append(line)
        else:
            head.append(line)
    kinds = ["footprint", "gr_", "segment", "via", "zone"]
    blocks = [_sorted_graphics(b) for b in blocks]
    blocks.sort(key=lambda b: (_rank(b[0], kinds), UUID.sub("", "\n".join(b))))
    body = "\n".join(head + [ln for b in blocks for ln in b] + tail)
    seen = {}

    def number(match):
        key = match.group(0)
        if key not in seen:
            seen[key] = str(uuid.uuid5(uuid.NAMESPACE_OID, f"pcb-{len(seen)}"))
        return seen[key]

    return UUID.sub(number, body)


def _sorted_graphics(block):
    """A footprint's one-line graphic items (``fp_line`` ...) sorted within each run."""
    out, run = [], []
    for line in block:
        if line.startswith("    (fp_") and _balance(line) == 0:
            run.append(line)
            continue
        out += sorted(run, key=lambda ln: UUID.sub("", ln))
        run = []
        out.append(line)
    return out + sorted(run, key=lambda ln: UUID.sub("", ln))


def _balance(line):
    """Opening minus closing parentheses outside quoted strings."""
    inside = re.sub(r'"(?:[^"\\]|\\.)*"', "", line)
    return inside.count("(") - inside.count(")")


def _item(line):
    return line.startswith(("  (footprint", "  (gr_", "  (segment", "  (via", "  (zone"))


def _rank(line, kinds):
    return next(k for k, kind in enumerate(kinds) if line.startswith("  (" + kind))


def main():
    plan = json.loads(Path(sys.argv[1]).read_text())
    out = Path(sys.argv[2])
    board = build(plan)
    path = out / "board.kicad_pcb"
    pcbnew.SaveBoard(str(path), board)
    path.write_text(normal_form(path.read_text()))
    result = drc(path, out)
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import pcbnew_plots

    pcbnew_plots.plot(pcbnew.LoadBoard(str(path)), out / "fab", out, plan["name"])
    (out / "result.txt").write_text("".join(f"{k} {v}\n" for k, v in sorted(result.items())))


if __name__ == "__main__":
    main()
