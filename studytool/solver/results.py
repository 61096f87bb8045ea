"""Results of one crossing: histories, maxima, amplification factors (seed Art. 11, 16, 17).

Every effect is taken in the sense of its static extreme (M2, M3 hogging,
others as their static maximum) unless the section fixes it. With Γ_s, Γ_d the
static and dynamic histories and Γ_sm the maximum static value:

- A.F. = max Γ_d / Γ_sm (the amplification factor; for P, max P / P_st);
- Λ_d = Γ_d / Γ_sm, Λ_s = Γ_s / Γ_sm (the truss seed's amplification factors);
- impact factor I = max|Λ_d| − 1;
- dynamic increment D.I. = (Γ_d − Γ_s) / Γ_sm;
- ξ = position of the leading contact over the bridge length at the maximum.

Maxima are taken over every ``sampling``-th step (1: every step; the seed: N/100).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from studytool.bridges.base import Effect, FloatArray


ZERO_STATIC = 1e-9  # a static maximum below this fraction of its kind's largest is taken as zero


class EffectMaximum(NamedTuple):
    """Maximum of one effect: sense (+1/−1), maximum static Γ_sm, maximum dynamic,
    amplification factor, ξ at the dynamic and at the static maximum, impact factor."""

    name: str
    sense: int
    max_static: float
    max_dynamic: float
    amplification_factor: float
    xi: float
    xi_static: float
    impact_factor: float


@dataclass(frozen=True, eq=False)
class CrossingResult:
    """Histories (one row per step) and derived maxima of one crossing."""

    effects: tuple[Effect, ...]
    time: FloatArray
    front_position: FloatArray
    bridge_length: float
    steps: int
    time_step: float
    speed: float
    sampling: int
    dynamic: FloatArray
    static: FloatArray
    interaction: FloatArray
    static_loads: FloatArray
    spring_force: FloatArray
    shortening: FloatArray
    slip: np.ndarray
    nodal_deflection: FloatArray
    nodal_velocity: FloatArray
    nodal_acceleration: FloatArray
    periods: FloatArray
    masses: FloatArray
    stiffness: FloatArray
    static_envelope: tuple[FloatArray, FloatArray] | None = None
    _cache: dict[str, object] = field(default_factory=dict, repr=False)

    @property
    def xi(self) -> FloatArray:
        """ξ: leading contact's position over the bridge length (exceeds 1 while rear axles are on)."""
        return self.front_position / self.bridge_length

    @property
    def effect_names(self) -> tuple[str, ...]:
        names = self._cache.get("names")
        if names is None:
            names = self._cache["names"] = tuple(e.name for e in self.effects)
        return names  # type: ignore[return-value]

    def index(self, name: str) -> int:
        try:
            return self.effect_names.index(name)
        except ValueError:
            msg = f"effect {name!r}: not among this result's effects {', '.join(self.effect_names)}"
            raise KeyError(msg) from None

    def _sampled(self) -> slice:
        """The sampled steps (a slice, so that sampled histories are views)."""
        return slice(0, None, self.sampling)

    def maxima(self) -> dict[str, EffectMaximum]:
        """Maximum static and dynamic value, A.F., ξ and impact factor of every effect."""
        if "maxima" in self._cache:
            return self._cache["maxima"]  # type: ignore[return-value]
        idx = self._sampled()
        st, dy = self.static[idx], self.dynamic[idx]
        fixed = np.array([e.sense for e in self.effects])
        st_max, st_min = st.max(axis=0), st.min(axis=0)
        if self.static_envelope is not None:  # exact extremes between the steps
            st_max = np.maximum(st_max, self.static_envelope[0])
            st_min = np.minimum(st_min, self.static_envelope[1])
        auto = np.where(st_max >= -st_min, 1, -1)
        sense = np.where(fixed != 0, fixed, auto)
        s_st, s_dy = st * sense, dy * sense
        i_st, i_dy = np.argmax(s_st, axis=0), np.argmax(s_dy, axis=0)
        cols = np.arange(sense.size)
        gsm = np.where(sense > 0, st_max, -st_min)
        gdm = s_dy[i_dy, cols]
        # An effect that the static loads do not reach (a zero-force member) has no A.F.
        kinds = np.array([e.kind for e in self.effects])
        scale = np.array([np.abs(gsm[kinds == k]).max() for k in kinds])
        defined = gsm > ZERO_STATIC * scale
        with np.errstate(divide="ignore", invalid="ignore"):
            af = np.where(defined, gdm / gsm, np.nan)
            impact = np.where(defined, np.abs(dy).max(axis=0) / gsm - 1.0, np.nan)
        xi = self.xi[idx]
        rows = zip(
            self.effect_names, sense.tolist(), gsm.tolist(), gdm.tolist(), af.tolist(),
            xi[i_dy].tolist(), xi[i_st].tolist(), impact.tolist(), strict=True,
        )  # fmt: skip
        out = {row[0]: EffectMaximum(*row) for row in rows}
        self._cache["maxima"] = out
        return out

    @property
    def amplification_factors(self) -> dict[str, float]:
        """A.F. of the interaction force of each axle (P1, P2, …) and of every effect."""
        out = {f"P{i + 1}": v for i, v in enumerate(self.interaction_amplification())}
        out.update({k: m.amplification_factor for k, m in self.maxima().items()})
        return out

    def interaction_amplification(self) -> FloatArray:
        """max P_i / P_st,i over the sampled steps while axle i is on the bridge (or its approach)."""
        idx = self._sampled()
        return self.interaction[idx].max(axis=0) / self.static_loads

    def interaction_xi(self) -> FloatArray:
        """ξ of the maximum interaction force of each axle."""
        idx = self._sampled()
        return self.xi[idx][np.argmax(self.interaction[idx], axis=0)]

    def normalised(self, name: str) -> tuple[FloatArray, FloatArray]:
        """Dynamic and static history over the magnitude of the maximum static value |Γ_sm| (signs kept, as Table 1)."""
        k = self.index(name)
        m = self.maxima()[name]
        scale = 1.0 / m.max_static
        return self.dynamic[:, k] * scale, self.static[:, k] * scale

    def dynamic_increment(self, name: str) -> FloatArray:
        """(Γ_d − Γ_s)/Γ_sm, in the effect's sense."""
        dyn, st = self.normalised(name)
        return dyn - st

    def jerk(self, name: str) -> FloatArray:
        """Third time derivative of an effect's dynamic history [units/time³], by central differences
        (as the seed computed it, Art. 27); NaN at the two steps at each end."""
        k = self.index(name)
        f = self.dynamic[:, k]
        out = np.full(f.size, np.nan)
        dt3 = self.time_step**3
        out[2:-2] = (f[4:] - 2 * f[3:-1] + 2 * f[1:-3] - f[:-4]) / (2 * dt3)
        return out
