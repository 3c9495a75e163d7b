"""Protocols as data: an experiment is a sequence of steps under fixed conditions.

All values are in internal units (ms, nm, nm/ms); relative forces are fractions of the
isometric tension T0. Objects are immutable and validated where they are built (loader.py).
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Activate:
    """Tetanic activation from rest (N_s = 0) at fixed length, held for ``duration``."""

    duration: float  #: [ms]
    kind: str = "activate"


@dataclass(frozen=True)
class Hold:
    """Isometric hold at the current length."""

    duration: float  #: [ms]
    kind: str = "hold"


@dataclass(frozen=True)
class Ramp:
    """Constant sliding velocity (isovelocity) for ``duration``."""

    velocity: float  #: [nm/ms per half-sarcomere], + = stretch
    duration: float  #: [ms]
    kind: str = "ramp"


@dataclass(frozen=True)
class LengthStep:
    """A length change with the thesis's fifth-order polynomial profile (Sec. 5.2), then a hold."""

    amplitude: float  #: [nm per half-sarcomere], + = stretch
    duration: float  #: [ms] of the change itself (0.01-5 ms)
    recovery: float  #: [ms] isometric hold after it
    kind: str = "length_step"


@dataclass(frozen=True)
class LengthTrace:
    """An arbitrary length change per half-sarcomere, linearly interpolated from a table."""

    time: tuple[float, ...]  #: [ms], from 0, increasing
    length: tuple[float, ...]  #: [nm] change from the length at the start of the step
    source: str = ""
    kind: str = "length_trace"

    @property
    def duration(self) -> float:
        return self.time[-1]


@dataclass(frozen=True)
class LoadClamp:
    """The fibre drives a load: a step (``ramp`` = 0) or a ramp to ``load`` T0, with apparatus
    mass and viscosity, and ``half_sarcomeres`` in series (muscle length / half-sarcomere length).
    """

    load: float  #: target external load [T0]
    ramp: float  #: [ms] duration of the load change (0 = step)
    duration: float  #: [ms] total, ramp included
    mass: float | None  #: weight of the moving mass [T0]; None = proportional to the load
    viscosity: float  #: [T0 / V_m], on the half-sarcomere velocity
    half_sarcomeres: float  #: number in series
    kind: str = "load_clamp"


Step = Activate | Hold | Ramp | LengthStep | LengthTrace | LoadClamp


@dataclass(frozen=True)
class Protocol:
    steps: tuple[Step, ...]
    name: str = ""
    pca: float = 4.5
    atp_mM: float = 5.0
    sarcomere_length_um: float = 2.1
    temperature_C: float = 1.0  #: the thesis's reference temperature (Sec. 5.3.3)
    tension_floor: float = 0.01  #: [T0] the fibre never goes slack below this (Sec. 5.2)
    source: str = field(default="", compare=False)

    @property
    def duration(self) -> float:
        return sum(step.duration if not isinstance(step, LengthStep) else step.duration + step.recovery
                   for step in self.steps)
