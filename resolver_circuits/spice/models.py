"""SPICE models written for this package: op-amp subcircuits and a small-signal diode.

Every function here is pure and returns ngspice text; nothing is copied from vendor models.
The figures come from the parts catalogue (``resolver_circuits.parts``), which cites them.

Op-amp structure (one subcircuit, pins ``inp inn out vcc vee``)::

    inp --[Vos]--+                  g: gain node, R1 || C1 to ground
                 |  Bgm: I = Isat*tanh(gm*vd/Isat)  ->  g  ->  Eout (x1) -> Rout -> out
    inn ---------+                  Dch, Dcl: clamp diodes that hold g inside
                                    [v(vee) + headroom_low, v(vcc) - headroom_high]

The input offset and the two input bias currents are subcircuit parameters (``vos``, ``ibp``,
``ibn``, defaulting to the model's figures), so a netlist can give every op-amp section its own
values on its instance line (``XU1A ... opamp_tl07x vos=-1.2e-3 ibp=3e-11 ibn=5e-11``).

``A_ol = gm*R1``, the dominant pole is ``1/(2*pi*R1*C1)`` so ``GBW = gm/(2*pi*C1)`` and the
slew rate is ``Isat/C1``. The clamp acts on the gain node itself, so the op-amp never winds up
when its loop opens (a precision rectifier whose feedback diode turns off): the gain node stops
within about 17 mV of the clamp level (two near-ideal diodes, emission coefficient 0.02, against
sources at ``vcc - headroom_high`` and ``vee + headroom_low``) and recovers at the slew rate.
Native diodes rather than a B-source clamp: ngspice limits their junction steps itself, and a DC
sweep of a resolver runs about five times faster than with the former softplus B-source (the
solutions agree within 10 nV). The ideal model (no pole, gm = 1e4 S) keeps a smooth softplus
B-source clamp ``max(x, 0) + s*ln(1 + exp(-|x|/s))``, with which Newton converges where stiff
diodes do not. ngspice's ``limit()`` is not used: in a B-source it is no clamp.

``limit_model`` is the guaranteed (datasheet-limit) version of a family: its output stops at the
guaranteed swing for the load it drives, fitted to the catalogue's swing table as a fixed
headroom plus a resistance (headroom = h0 + I_out x R_out through both tabulated loads).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, replace

from resolver_circuits.parts.diodes import D1N4148, Diode
from resolver_circuits.parts.opamps import opamp
from resolver_circuits.parts.types import OpAmpFamily

__all__ = [
    "OpAmpModel",
    "dc_model",
    "diode_model_text",
    "limit_model",
    "opamp_model",
    "preset",
]

_NAME = re.compile(r"[a-z][a-z0-9_]*")
_C1_F = 1e-9  # integrating capacitor of the macromodel; sets the scale of gm and Isat
_R1_IDEAL_OHM = 1e3  # gain-node resistor of the ideal model (no capacitor)
_SWING_V = 100.0  # the ideal gain node can reach +-100 V before its clamp: beyond any rail
_CLAMP_DIODE = "is=1e-15 n=0.02"  # near-ideal clamp diodes: ~17 mV at the slew current
_OVERSHOOT_V = 1e-3  # the ideal model's B-source clamp holds g within ~1 mV at Isat
_KNEE_V = 5e-3  # softness of that clamp's knee
_R2_OHM = 1e3  # resistor of the AC model's second-pole RC (its capacitor sets the pole)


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
        dc_only: a linear transconductance instead of the slew-limiting ``tanh`` (DC sweeps
            only: see ``limit_model``).
        second_pole_hz: a second pole after the gain node (a unity buffer into an RC);
            ``math.inf`` for none (the DC and transient models).
        input_diff_f, input_cm_f: input capacitance between the inputs and from each input to
            ground (0: none).
        loop_break: a 0 V source ``vinj`` with AC magnitude 1 between the gain node ``g`` and
            the buffer input ``gx`` that reads it: Middlebrook voltage injection into an ideal
            (infinite-impedance) controlled-source input, so the loop gain is exactly
            ``-v(g)/v(gx)`` (``validation.stability``).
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
    dc_only: bool = False
    second_pole_hz: float = math.inf
    input_diff_f: float = 0.0
    input_cm_f: float = 0.0
    loop_break: bool = False

    def __post_init__(self) -> None:
        if not _NAME.fullmatch(self.name):
            raise ValueError(f"op-amp model name {self.name!r} must match [a-z][a-z0-9_]*")
        positive = {
            "open_loop_gain": self.open_loop_gain,
            "gbw_hz": self.gbw_hz,
            "slew_rate_v_per_s": self.slew_rate_v_per_s,
            "input_resistance_ohm": self.input_resistance_ohm,
            "second_pole_hz": self.second_pole_hz,
        }
        for key, value in positive.items():
            if not value > 0:
                raise ValueError(f"op-amp {key} must be > 0, got {value!r}")
        non_negative = {
            "headroom_high_v": self.headroom_high_v,
            "headroom_low_v": self.headroom_low_v,
            "bias_current_a": self.bias_current_a,
            "output_resistance_ohm": self.output_resistance_ohm,
            "input_diff_f": self.input_diff_f,
            "input_cm_f": self.input_cm_f,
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
        lines = [f".subckt {self.name} inp inn out vcc vee params: {self.parameter_defaults}"]
        lines += self._input_stage_lines()
        if self.dc_only:
            lines.append(f"ggm 0 g ip inn {_fmt(gm)}")
        else:
            lines.append(f"bgm 0 g i={_fmt(isat)}*tanh({_fmt(gm / isat)}*(v(ip)-v(inn)))")
        lines.append(f"r1 g 0 {_fmt(r1)}")
        if c1 > 0:
            lines.append(f"c1 g 0 {_fmt(c1)}")
        lines += self._clamp_lines(isat)
        lines += self._output_lines()
        lines.append(f".ends {self.name}")
        return "\n".join(lines) + "\n"

    def _output_lines(self) -> list[str]:
        """Gain node -> (injection) -> (second pole) -> unity buffer -> output resistance."""
        lines, node = [], "g"
        if self.loop_break:
            lines.append("vinj gx g dc 0 ac 1")
            node = "gx"
        if math.isfinite(self.second_pole_hz):
            c2 = 1.0 / (2.0 * math.pi * _R2_OHM * self.second_pole_hz)
            lines += [f"e2 p2a 0 {node} 0 1", f"r2 p2a p2 {_fmt(_R2_OHM)}", f"c2 p2 0 {_fmt(c2)}"]
            node = "p2"
        if self.output_resistance_ohm > 0:
            lines.append(f"eout ob 0 {node} 0 1")
            lines.append(f"rout ob out {_fmt(self.output_resistance_ohm)}")
        else:
            lines.append(f"eout out 0 {node} 0 1")
        return lines

    @property
    def parameter_defaults(self) -> str:
        """The ``params:`` defaults: this model's offset and bias currents."""
        bias = _fmt(self.bias_current_a)
        return f"vos={_fmt(self.offset_v)} ibp={bias} ibn={bias}"

    def _input_stage_lines(self) -> list[str]:
        lines = ["vos ip inp dc {vos}", "ibp inp 0 dc {ibp}", "ibn inn 0 dc {ibn}"]
        if math.isfinite(self.input_resistance_ohm):
            lines.append(f"rin ip inn {_fmt(self.input_resistance_ohm)}")
        if self.input_diff_f > 0:
            lines.append(f"cdiff inp inn {_fmt(self.input_diff_f)}")
        if self.input_cm_f > 0:
            lines += [f"ccmp inp 0 {_fmt(self.input_cm_f)}", f"ccmn inn 0 {_fmt(self.input_cm_f)}"]
        return lines

    def _clamp_lines(self, isat_a: float) -> list[str]:
        if math.isinf(self.gbw_hz):  # the ideal model (gm = 1e4 S): a smooth B-source clamp,
            return [self._softplus_clamp(isat_a / _OVERSHOOT_V)]  # where diodes do not converge
        return [
            f"vch ch vcc dc {_fmt(-self.headroom_high_v)}",
            f"vcl cl vee dc {_fmt(self.headroom_low_v)}",
            "dch g ch dclamp",
            "dcl cl g dclamp",
            f".model dclamp d({_CLAMP_DIODE})",
        ]

    def _softplus_clamp(self, conductance_s: float) -> str:
        def softplus(x: str) -> str:
            return f"(max({x},0)+{_fmt(_KNEE_V)}*ln(1+exp(-abs({x})/{_fmt(_KNEE_V)})))"

        above = f"(v(g)-v(vcc)+{_fmt(self.headroom_high_v)})"
        below = f"(v(vee)+{_fmt(self.headroom_low_v)}-v(g))"
        return f"bclamp g 0 i={_fmt(conductance_s)}*({softplus(above)}-{softplus(below)})"


def opamp_model(family: OpAmpFamily) -> OpAmpModel:
    """The macro-model of a catalogue op-amp family (its typical datasheet figures)."""
    return OpAmpModel(
        name=f"opamp_{family.key}",
        open_loop_gain=family.open_loop_gain.typ,
        gbw_hz=family.gbw_hz,
        slew_rate_v_per_s=family.slew_rate_v_per_s.typ,
        headroom_high_v=family.headroom_v,
        headroom_low_v=family.headroom_v,
        offset_v=family.offset_v,
        bias_current_a=family.bias_current_a,
        output_resistance_ohm=family.output_resistance_ohm,
        input_resistance_ohm=family.input_resistance_ohm,
    )


def dc_model(family: OpAmpFamily) -> OpAmpModel:
    """The typical model of a family for DC sweeps: ``opamp_model`` with its input stage a
    linear transconductance (``dc_only``). Where every loop of a board is closed (a rectifier's
    second diode closes it when the first is off), the inputs are microvolts apart, where the
    ``tanh`` is linear, so the operating points agree; where an op-amp saturates, its diode
    clamp holds the gain node at the rail with either input stage (``tests/test_circuit_spice.py``:
    within 0.1 uV on the pins of a five-joint board, and the same peak outputs within 5 mV at
    2.5 times its torque box). ngspice needs fewer Newton steps: 1.3 to 1.4 times faster.

    The ideal model keeps its ``tanh``: its clamp is a B-source sized for the ``tanh``'s
    current limit, which a linear stage does not have, so a saturated ideal op-amp would run
    far past its rail (a clamp strong enough for a linear stage holds the output some mV
    short of the rail instead)."""
    if family.is_ideal:
        return opamp_model(family)
    return replace(opamp_model(family), dc_only=True)


def limit_model(family: OpAmpFamily) -> OpAmpModel:
    """The datasheet-limit macro-model of a family: minimum open-loop gain and slew rate, and an
    output that stops at the guaranteed swing into its load (``OpAmpFamily.swing``), fitted as
    headroom ``h0 + I x R``. Offset and bias currents default to zero: a board draw sets them
    per section (``validation.draws``).

    It is a DC model (``dc_only``): the input stage is a linear transconductance, not the
    slew-limiting ``tanh``. A converged DC point has microvolts across the inputs while the
    loop is closed (``tanh`` is linear there to 1e-9), and the clamp holds the gain node when
    the loop opens, so the operating points agree (within 10 nV on the built-ins) and a sweep
    runs about 40% faster. Transients use ``opamp_model``."""
    swing = sorted(family.swing, key=lambda s: s.load_ohm)
    h0, r_ohm = swing[-1].headroom_v, family.output_resistance_ohm
    if len(swing) >= 2 and swing[0].load_ohm > 0:
        rail = 15.0  # the swing table is for +-15 V supplies
        heavy, light = swing[0], swing[-1]
        i_heavy = (rail - heavy.headroom_v) / heavy.load_ohm
        i_light = (rail - light.headroom_v) / light.load_ohm
        r_ohm = max((heavy.headroom_v - light.headroom_v) / (i_heavy - i_light), 0.0)
        h0 = light.headroom_v - i_light * r_ohm
    return replace(
        opamp_model(family),
        name=f"opamp_{family.key}_limit",
        open_loop_gain=family.open_loop_gain.worst or family.open_loop_gain.typ,
        slew_rate_v_per_s=family.slew_rate_v_per_s.worst or family.slew_rate_v_per_s.typ,
        headroom_high_v=h0,
        headroom_low_v=h0,
        offset_v=0.0,
        bias_current_a=0.0,
        output_resistance_ohm=r_ohm,
        dc_only=True,
    )


def preset(name: str) -> OpAmpModel:
    """The macro-model of the catalogue op-amp ``name`` (``parts.opamps.OPAMP_NAMES``).

    Raises:
        SpecError: ``name`` is not in the catalogue; the message lists the valid names.
    """
    return opamp_model(opamp(name))


def diode_model_text(diode: Diode = D1N4148) -> str:
    """The diode's ``.model`` card (its parameters and their source: ``parts.diodes``)."""
    if not _NAME.fullmatch(diode.key):
        raise ValueError(f"diode model name {diode.key!r} must match [a-z][a-z0-9_]*")
    values = (
        ("is", diode.saturation_current_a),
        ("n", diode.emission),
        ("rs", diode.series_ohm),
        ("cjo", diode.junction_f),
        ("m", diode.grading),
        ("vj", diode.junction_v),
        ("tt", diode.transit_s),
        ("bv", diode.breakdown_v),
        ("ibv", diode.breakdown_a),
    )
    return f".model {diode.key} d(" + " ".join(f"{k}={v:g}" for k, v in values) + ")\n"
