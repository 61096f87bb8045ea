"""Tire and suspension springs in series with interleaf friction (seed Fig. 6, Art. 6.2, 9.2).

Per axle: a tire spring ``k_t`` in series with a suspension spring ``k_s``
that a friction device of limit ``F' = μ·P_st`` holds while ``|F| < F'``.
``k_ts = k_t k_s / (k_t + k_s)`` is the series stiffness. With
``S = P − P_st`` the spring force above static and ``u`` the shortening of the
assembly (both from the static position):

- stick:  ``S = k_t (u − u_s)`` with the suspension deflection ``u_s`` frozen;
- slip:   ``F = S − k_s u_s = ±F'``, so ``S = k_ts u ± F' k_t/(k_t + k_s)``.

μ = ∞ never slips (the axle rides on its tires), μ = 0 always slips (tires and
suspension in series). Two update rules are offered:

- ``exact`` (default): return mapping of the slider inside each step;
- ``seed``: the seed's four-case rule of Art. 9.2, which keeps the stiffness of
  a step constant and shifts the lines u^u, u^l by Δu when it engages.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from studytool.errors import ModelError

FRICTION_RULES = ("exact", "seed")


@dataclass(frozen=True)
class Suspension:
    """One axle's springs: tire stiffness ``k_t``, series stiffness ``k_ts`` (≤ k_t),
    friction coefficient ``μ = F'/P_st`` (``math.inf``: never slips), and the optional
    viscous dampers of the seed's full model (Fig. 2; its program neglected them):
    ``tire_damping`` c_t beside the tire spring and ``suspension_damping`` c_s beside
    the suspension spring and its friction [force·time/length]; off by default."""

    tire_stiffness: float
    series_stiffness: float | None = None
    friction_coefficient: float = math.inf
    tire_damping: float = 0.0
    suspension_damping: float = 0.0

    def __post_init__(self) -> None:
        kt, kts = self.tire_stiffness, self.series_stiffness
        if not (kt > 0 and math.isfinite(kt)):
            msg = f"tire stiffness k_t: found {kt}; expected a positive finite stiffness"
            raise ModelError(msg)
        if kts is not None and not 0 < kts <= kt:
            msg = (
                f"series stiffness k_ts: found {kts}; expected 0 < k_ts ≤ k_t = {kt:g} "
                "(tire and suspension in series are softer than the tire alone)"
            )
            raise ModelError(msg)
        if not self.friction_coefficient >= 0:
            msg = f"friction coefficient μ: found {self.friction_coefficient}; expected 0 or more (inf: never slips)"
            raise ModelError(msg)
        if self.friction_coefficient < math.inf and kts is None:
            msg = "series stiffness k_ts: missing; a finite friction coefficient μ needs the series stiffness"
            raise ModelError(msg)
        for name in ("tire_damping", "suspension_damping"):
            if not getattr(self, name) >= 0:
                msg = f"{name} c: found {getattr(self, name)}; expected 0 or more"
                raise ModelError(msg)
        if self.suspension_damping and self.suspension_stiffness == math.inf:
            msg = "suspension_damping c_s: found a damper without a suspension spring; give the series stiffness k_ts"
            raise ModelError(msg)

    @property
    def suspension_stiffness(self) -> float:
        """k_s from 1/k_ts = 1/k_t + 1/k_s; ``inf`` when there is no suspension spring."""
        kt, kts = self.tire_stiffness, self.series_stiffness
        if kts is None or kts >= kt:
            return math.inf
        return kt * kts / (kt - kts)
