"""SPICE models written for this package: op-amp subcircuits and a small-signal diode.

Every function here is pure and returns ngspice text; nothing is copied from vendor models.
The figures of the presets are datasheet typical values, cited where each preset is defined.

Op-amp structure (one subcircuit, pins ``inp inn out vcc vee``)::

    inp --[Vos]--+                  g: gain node, R1 || C1 to ground
                 |  Bgm: I = Isat*tanh(gm*vd/Isat)  ->  g  ->  Eout (x1) -> Rout -> out
    inn ---------+                  Bclamp: smooth, stiff conductance that holds g inside
                                    [v(vee) + headroom_low, v(vcc) - headroom_high]

``A_ol = gm*R1``, the dominant pole is ``1/(2*pi*R1*C1)`` so ``GBW = gm/(2*pi*C1)`` and the
slew rate is ``Isat/C1``. The clamp acts on the gain node itself, so the op-amp never winds up
when its loop opens (a precision rectifier whose feedback diode turns off): the gain node stops
within a few mV of the clamp level and recovers at the slew rate. The clamp is a softplus
``max(x, 0) + s*ln(1 + exp(-|x|/s))``: smooth, no exponential overflow, and exponentially small
outside its knee, which keeps Newton's method well behaved. ngspice's ``limit()`` is not used:
in a B-source it is not a clamp.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

__all__ = [
    "DIODE_1N4148",
    "PRESET_NAMES",
    "OpAmpModel",
    "diode_model_text",
    "preset",
]

_NAME = re.compile(r"[a-z][a-z0-9_]*")
_C1_F = 1e-9  # integrating capacitor of the macromodel; sets the scale of gm and Isat
_R1_IDEAL_OHM = 1e3  # gain-node resistor of the ideal model (no capacitor)
_SWING_V = 100.0  # the ideal gain node can reach +-100 V before its clamp: beyond any rail
_OVERSHOOT_V = 1e-3  # the clamp holds the gain node within ~1 mV once Isat flows into it
_KNEE_V = 5e-3  # softness of the clamp knee


def _fmt(value: float) -> str:
    """Fixed, deterministic number formatting for netlists."""
    return f"{value:.9g}"


@dataclass(frozen=True, slots=True)
class OpAmpModel:
    """Parameters of an op-amp subcircuit (SI units).

    Attributes:
        name: subcircuit name, ``[a-z][a-z0-9_]*``.
        open_loop_gain: DC open-loop gain A_ol, V/V.
        gbw_hz: gain-bandwidth product; ``math.inf`` for no pole (the ideal model).
        slew_rate_v_per_s: slew-rate limit; ``math.inf`` for none.
        headroom_high_v: smallest distance of the output from ``vcc``.
        headroom_low_v: smallest distance of the output from ``vee``.
        offset_v: input offset voltage, in series with ``inp``.
        bias_current_a: input bias current drawn by each input pin.
        output_resistance_ohm: open-loop output resistance.
        input_resistance_ohm: differential input resistance; ``math.inf`` for none.
    """

    name: str
    open_loop_gain: float
    gbw_hz: float
    slew_rate_v_per_s: float
    headroom_high_v: float
    headroom_low_v: float
    offset_v: float = 0.0
    bias_current_a: float = 0.0
    output_resistance_ohm: float = 0.0
    input_resistance_ohm: float = math.inf

    def __post_init__(self) -> None:
        if not _NAME.fullmatch(self.name):
            raise ValueError(f"op-amp model name {self.name!r} must match [a-z][a-z0-9_]*")
        positive = {
            "open_loop_gain": self.open_loop_gain,
            "gbw_hz": self.gbw_hz,
            "slew_rate_v_per_s": self.slew_rate_v_per_s,
            "input_resistance_ohm": self.input_resistance_ohm,
        }
        for key, value in positive.items():
            if not value > 0:
                raise ValueError(f"op-amp {key} must be > 0, got {value!r}")
        non_negative = {
            "headroom_high_v": self.headroom_high_v,
            "headroom_low_v": self.headroom_low_v,
            "bias_current_a": self.bias_current_a,
            "output_resistance_ohm": self.output_resistance_ohm,
        }
        for key, value in non_negative.items():
            if not (value >= 0 and math.isfinite(value)):
                raise ValueError(f"op-amp {key} must be finite and >= 0, got {value!r}")
        if not math.isfinite(self.offset_v):
            raise ValueError(f"op-amp offset_v must be finite, got {self.offset_v!r}")

    def subckt_text(self) -> str:
        """Return the ``.subckt <name> inp inn out vcc vee`` ... ``.ends`` definition."""
        if math.isinf(self.gbw_hz):
            r1, gm, c1 = _R1_IDEAL_OHM, self.open_loop_gain / _R1_IDEAL_OHM, 0.0
        else:
            c1 = _C1_F
            gm = 2.0 * math.pi * c1 * self.gbw_hz
            r1 = self.open_loop_gain / gm
        if c1 > 0 and math.isfinite(self.slew_rate_v_per_s):
            isat = self.slew_rate_v_per_s * c1
        elif c1 > 0:  # a pole but no slew limit: a tanh linear range of 1 V
            isat = gm * 1.0
        else:  # the ideal model: enough current to swing the gain node by 100 V
            isat = _SWING_V / r1
        lines = [f".subckt {self.name} inp inn out vcc vee"]
        lines += self._input_stage_lines()
        lines.append(f"bgm 0 g i={_fmt(isat)}*tanh({_fmt(gm / isat)}*(v(ip)-v(inn)))")
        lines.append(f"r1 g 0 {_fmt(r1)}")
        if c1 > 0:
            lines.append(f"c1 g 0 {_fmt(c1)}")
        lines.append(self._clamp_line(isat / _OVERSHOOT_V))
        if self.output_resistance_ohm > 0:
            lines.append("eout ob 0 g 0 1")
            lines.append(f"rout ob out {_fmt(self.output_resistance_ohm)}")
        else:
            lines.append("eout out 0 g 0 1")
        lines.append(f".ends {self.name}")
        return "\n".join(lines) + "\n"

    def _input_stage_lines(self) -> list[str]:
        lines = [f"vos ip inp dc {_fmt(self.offset_v)}"]
        if self.bias_current_a > 0:
            lines.append(f"ibp inp 0 dc {_fmt(self.bias_current_a)}")
            lines.append(f"ibn inn 0 dc {_fmt(self.bias_current_a)}")
        if math.isfinite(self.input_resistance_ohm):
            lines.append(f"rin ip inn {_fmt(self.input_resistance_ohm)}")
        return lines

    def _clamp_line(self, conductance_s: float) -> str:
        def softplus(x: str) -> str:
            return f"(max({x},0)+{_fmt(_KNEE_V)}*ln(1+exp(-abs({x})/{_fmt(_KNEE_V)})))"

        above = f"(v(g)-v(vcc)+{_fmt(self.headroom_high_v)})"
        below = f"(v(vee)+{_fmt(self.headroom_low_v)}-v(g))"
        return f"bclamp g 0 i={_fmt(conductance_s)}*({softplus(above)}-{softplus(below)})"


IDEAL = OpAmpModel(
    name="opamp_ideal",
    open_loop_gain=1e7,
    gbw_hz=math.inf,
    slew_rate_v_per_s=math.inf,
    headroom_high_v=0.0,
    headroom_low_v=0.0,
)
"""Ideal op-amp: A_ol = 1e7 (140 dB), no pole, no slew limit, output clamped to the rails."""

TL07X = OpAmpModel(
    name="opamp_tl07x",
    open_loop_gain=200e3,
    gbw_hz=3e6,
    slew_rate_v_per_s=13e6,
    headroom_high_v=1.5,
    headroom_low_v=1.5,
    offset_v=3e-3,
    bias_current_a=65e-12,
    output_resistance_ohm=100.0,
    input_resistance_ohm=1e12,
)
"""TL072/TL074-class JFET op-amp, TI datasheet (SLOS080) typical figures at 25 C, +-15 V:
A_VD = 200 V/mV (R_L >= 2 kOhm), GBW = 3 MHz, SR = 13 V/us, V_IO = 3 mV, I_IB = 65 pA,
r_i = 1e12 Ohm, V_OM = +-13.5 V (R_L = 10 kOhm), i.e. 1.5 V of headroom to each rail.
The 100 Ohm open-loop output resistance is an assumption (not a datasheet figure)."""

OPA2277 = OpAmpModel(
    name="opamp_opa2277",
    open_loop_gain=10 ** (134 / 20),
    gbw_hz=1e6,
    slew_rate_v_per_s=0.8e6,
    headroom_high_v=1.2,
    headroom_low_v=1.2,
    offset_v=10e-6,
    bias_current_a=0.5e-9,
    output_resistance_ohm=50.0,
)
"""OPA2277-class precision op-amp, TI datasheet (SBOS079) typical figures at 25 C:
A_OL = 134 dB (R_L = 10 kOhm), GBW = 1 MHz, SR = 0.8 V/us, V_OS = +-10 uV (+-20 uV for the
dual, typical range 10-20 uV), I_B = +-0.5 nA, output swing to within about 1.2 V of either
rail (R_L = 10 kOhm). The 50 Ohm open-loop output resistance is an assumption."""

_PRESETS: dict[str, OpAmpModel] = {"ideal": IDEAL, "tl07x": TL07X, "opa2277": OPA2277}
PRESET_NAMES: tuple[str, ...] = tuple(sorted(_PRESETS))


def preset(name: str) -> OpAmpModel:
    """Look up an op-amp model preset.

    Args:
        name: one of ``PRESET_NAMES`` ("ideal", "opa2277", "tl07x"), case-insensitive.

    Returns:
        The frozen ``OpAmpModel``.

    Raises:
        ValueError: ``name`` is not a preset; the message lists the valid names.
    """
    model = _PRESETS.get(name.strip().lower())
    if model is None:
        valid = ", ".join(repr(n) for n in PRESET_NAMES)
        raise ValueError(f"unknown op-amp model {name!r}; expected one of {valid}")
    return model


DIODE_1N4148 = "d1n4148"
"""Name of the diode ``.model`` written by ``diode_model_text()``."""


def diode_model_text(name: str = DIODE_1N4148) -> str:
    """Return a 1N4148-class small-signal diode ``.model`` card.

    Fitted by hand to public datasheet figures (onsemi/Vishay 1N4148): V_F about 0.62 V at
    1 mA and 0.73 V at 10 mA (1.0 V max), C_T <= 4 pF at 0 V, t_rr <= 4 ns (TT = 5 ns),
    V_BR = 100 V at I_R = 100 uA. IS = 2.7 nA, N = 1.85, RS = 0.5 Ohm.

    Args:
        name: model name, ``[a-z][a-z0-9_]*``.

    Returns:
        One ``.model`` line ending with a newline.

    Raises:
        ValueError: ``name`` is not a valid model name.
    """
    if not _NAME.fullmatch(name):
        raise ValueError(f"diode model name {name!r} must match [a-z][a-z0-9_]*")
    return (
        f".model {name} d(is=2.7e-9 n=1.85 rs=0.5 cjo=4e-12 m=0.333 vj=0.5 tt=5e-9"
        " bv=100 ibv=1e-4)\n"
    )
