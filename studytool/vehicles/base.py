"""What the solver needs from any vehicle: a small linear system plus contact springs.

A vehicle has ``q`` coordinates (support points of sprung masses, body
bounce/pitch/roll) with ``M q̈ + C q̇ + K q = −Lᵀ S``, where ``S`` are the
contact springs' forces above static and ``L`` maps ``q`` to the spring ends
above each contact. The force on the deck at contact ``i`` is
``P_i = P_st,i + S_i − m_u,i ÿ_P,i`` (``m_u`` an unsprung mass following the
deck, zero for the highway load units). Contacts are ordered front to back
with their ``offsets`` behind the leading contact.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray
from scipy import linalg

from studytool.errors import ModelError

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class VehicleSystem:
    """Resolved numeric vehicle (consistent units).

    mass, damping, stiffness: (nq, nq); contact_map L: (nc, nq); offsets,
    static_loads P_st, unsprung_masses m_u, tire_stiffness k_t,
    suspension_stiffness k_s (inf: none), friction_limit F' (inf: never
    slips), tire_damping c_t and suspension_damping c_s: (nc,); tracks: (nc,) deck track of each contact;
    initial_spring_force S(0), initial_friction F(0): (nc,); initial_velocity
    q̇(0): (nq,).
    """

    mass: FloatArray
    damping: FloatArray
    stiffness: FloatArray
    contact_map: FloatArray
    offsets: FloatArray
    tracks: NDArray[np.int64]
    static_loads: FloatArray
    unsprung_masses: FloatArray
    tire_stiffness: FloatArray
    suspension_stiffness: FloatArray
    friction_limit: FloatArray
    tire_damping: FloatArray
    suspension_damping: FloatArray
    initial_spring_force: FloatArray
    initial_friction: FloatArray
    initial_velocity: FloatArray

    @cached_property
    def contact_map_is_identity(self) -> bool:
        """True when each contact spring acts on its own coordinate (the highway units)."""
        cmap = self.contact_map
        return cmap.shape[0] == cmap.shape[1] and bool((cmap == np.eye(cmap.shape[0])).all())

    @property
    def contacts(self) -> int:
        return int(self.offsets.size)

    @property
    def total_length(self) -> float:
        return float(self.offsets.max()) if self.offsets.size else 0.0

    def series_stiffness(self) -> FloatArray:
        ks = self.suspension_stiffness
        kt = self.tire_stiffness
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(np.isinf(ks), kt, kt * ks / (kt + ks))

    def rigid_support_frequencies(self) -> FloatArray:
        """Natural frequencies [Hz] of the vehicle on a rigid deck, springs at their small-motion stiffness."""
        kc = np.where(self.friction_limit == 0, self.series_stiffness(), self.tire_stiffness)
        kq = self.stiffness + self.contact_map.T @ (kc[:, None] * self.contact_map)
        w2 = linalg.eigh(kq, self.mass, eigvals_only=True)
        return np.sqrt(np.clip(w2, 0.0, None)) / (2 * np.pi)


def convoy(vehicles: list[VehicleSystem], gaps: list[float]) -> VehicleSystem:
    """Several vehicles in one run, front to back; ``gaps[i]`` is the distance from the
    last contact of vehicle i to the first contact of vehicle i + 1."""
    if len(gaps) != len(vehicles) - 1:
        msg = f"convoy gaps: found {len(gaps)}; expected {len(vehicles) - 1} (one between each pair of vehicles)"
        raise ModelError(msg)
    for g in gaps:
        if not g > 0:
            msg = f"convoy gap: found {g}; expected a positive distance between vehicles"
            raise ModelError(msg)
    shift = 0.0
    offsets = []
    for i, v in enumerate(vehicles):
        offsets.append(v.offsets + shift)
        if i < len(gaps):
            shift += v.total_length + gaps[i]

    def cat(name: str) -> FloatArray:
        return np.concatenate([getattr(v, name) for v in vehicles])

    return VehicleSystem(
        mass=linalg.block_diag(*[v.mass for v in vehicles]),
        damping=linalg.block_diag(*[v.damping for v in vehicles]),
        stiffness=linalg.block_diag(*[v.stiffness for v in vehicles]),
        contact_map=linalg.block_diag(*[v.contact_map for v in vehicles]),
        offsets=np.concatenate(offsets),
        tracks=np.concatenate([v.tracks for v in vehicles]),
        static_loads=cat("static_loads"),
        unsprung_masses=cat("unsprung_masses"),
        tire_stiffness=cat("tire_stiffness"),
        suspension_stiffness=cat("suspension_stiffness"),
        friction_limit=cat("friction_limit"),
        tire_damping=cat("tire_damping"),
        suspension_damping=cat("suspension_damping"),
        initial_spring_force=cat("initial_spring_force"),
        initial_friction=cat("initial_friction"),
        initial_velocity=cat("initial_velocity"),
    )
