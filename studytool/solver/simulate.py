"""One crossing: geometry before the loop, the compiled Newmark loop, responses after it.

Positions are exact: at step s the leading contact is at ``x = s·ℓ_b/N``
(ℓ_b the bridge length, N the steps over the leading contact's crossing) and
every other contact at its offset behind. The run starts when the leading
contact enters and ends at the first step at which the last contact is at or
past the far end, optionally followed by free vibration. A contact exactly on
a support counts as on the bridge and loads that support directly (so R1 is
P at entry and the end reaction is P as the last axle reaches the abutment).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from scipy import linalg

from studytool.bridges.base import BridgeModel, FloatArray
from studytool.errors import ModelError, SolverError
from studytool.solver import newmark
from studytool.solver.results import CrossingResult
from studytool.vehicles.base import VehicleSystem

Profile = Callable[[FloatArray], FloatArray] | tuple[FloatArray, FloatArray] | None

_GAMMA = 0.5


@dataclass(frozen=True)
class Settings:
    """Integration settings.

    steps: N over the leading contact's crossing of the bridge (the seed's way),
    or None to choose Δt = T_min / steps_per_period from the shortest period of
    the coupled system; newmark_beta β (1/6 linear acceleration, the seed; 1/4
    average acceleration, unconditionally stable, the default); damping_ratio
    c/c_cr in the fundamental mode with damping_model "mass" (C = 2ζω₁M, the
    seed's) or "rayleigh" (ζ in modes 1 and 2); friction_rule "exact" or "seed";
    sampling: maxima over every k-th step (the seed: N/100); free_vibration:
    time after the last contact leaves, in fundamental periods T_b.
    """

    steps: int | None = 600
    newmark_beta: float = 0.25
    damping_ratio: float = 0.0
    damping_model: str = "mass"
    friction_rule: str = "exact"
    sampling: int = 1
    free_vibration: float = 0.0
    steps_per_period: int = 20

    def __post_init__(self) -> None:
        if self.steps is not None and (int(self.steps) != self.steps or self.steps < 2):
            msg = f"steps N: found {self.steps}; expected a whole number of steps, 2 or more (or None for automatic)"
            raise ModelError(msg)
        if not 0 < self.newmark_beta <= 0.5:
            msg = f"newmark_beta β: found {self.newmark_beta}; expected 0 < β ≤ 1/2 (1/6 the seed, 1/4 default)"
            raise ModelError(msg)
        if not 0 <= self.damping_ratio < 1:
            msg = f"damping_ratio c/c_cr: found {self.damping_ratio}; expected 0 ≤ c/c_cr < 1"
            raise ModelError(msg)
        if self.damping_model not in ("mass", "rayleigh"):
            msg = f"damping_model: found {self.damping_model!r}; expected 'mass' or 'rayleigh'"
            raise ModelError(msg)
        if self.friction_rule not in ("exact", "seed"):
            msg = f"friction_rule: found {self.friction_rule!r}; expected 'exact' or 'seed'"
            raise ModelError(msg)
        if int(self.sampling) != self.sampling or self.sampling < 1:
            msg = f"sampling: found {self.sampling}; expected a whole number of steps, 1 or more"
            raise ModelError(msg)
        if not self.free_vibration >= 0:
            msg = f"free_vibration: found {self.free_vibration}; expected 0 or more fundamental periods"
            raise ModelError(msg)
        if int(self.steps_per_period) != self.steps_per_period or self.steps_per_period < 4:
            msg = f"steps_per_period: found {self.steps_per_period}; expected a whole number, 4 or more"
            raise ModelError(msg)


@dataclass(frozen=True, eq=False)
class BridgeDynamics:
    """Matrices of the bridge model with its damping: M (diag), C, K, periods."""

    masses: FloatArray
    damping: FloatArray
    stiffness: FloatArray
    periods: FloatArray
    modes: FloatArray = field(repr=False)
    omega: FloatArray = field(repr=False)
    modal_damping: FloatArray = field(repr=False)

    def effective_inverse(self, ib: float, ig: float) -> FloatArray:
        """(K + M/(βΔt²) + γC/(βΔt))⁻¹ from the mass-normalised modes: C is diagonal in them
        for mass-proportional and Rayleigh damping, so the inverse is Φ diag(1/d) Φᵀ."""
        d = self.omega**2 + ib + ig * self.modal_damping
        return np.ascontiguousarray((self.modes / d) @ self.modes.T)

    @classmethod
    def build(cls, model: BridgeModel, settings: Settings) -> BridgeDynamics:
        m = np.asarray(model.masses, dtype=float)
        k = np.asarray(model.stiffness, dtype=float)
        omega, modes = modal_analysis(model)
        zeta = settings.damping_ratio
        if settings.damping_model == "mass" or omega.size < 2:
            a_m, b_k = 2 * zeta * omega[0], 0.0
        else:
            w1, w2 = omega[0], omega[1]
            a_m, b_k = 2 * zeta * w1 * w2 / (w1 + w2), 2 * zeta / (w1 + w2)
        c = a_m * np.diag(m) + b_k * k if zeta else np.zeros_like(k)
        return cls(m, c, k, 2 * np.pi / omega, modes, omega, a_m + b_k * omega**2)


def _model_cache(model: BridgeModel) -> dict[object, object]:
    """A per-model cache of derived arrays (models are immutable once built)."""
    cache = getattr(model, "_studytool_cache", None)
    if cache is None:
        cache = {}
        model._studytool_cache = cache  # type: ignore[attr-defined]
    return cache


CACHE_KIND_LIMIT = 16  # entries of one kind kept per model: memory stays bounded across very different studies


def _cached(model: BridgeModel, key: tuple[object, ...], build: Callable[[], object]) -> object:
    """``build()`` once per model and ``key`` (key[0] names the kind); the oldest half of a kind
    is dropped when it reaches ``CACHE_KIND_LIMIT`` entries."""
    cache = _model_cache(model)
    hit = cache.get(key)
    if hit is None:
        same_kind = [k for k in cache if isinstance(k, tuple) and k[0] == key[0]]
        if len(same_kind) >= CACHE_KIND_LIMIT:
            for k in same_kind[: CACHE_KIND_LIMIT // 2]:
                del cache[k]
        hit = cache[key] = build()
    return hit


def modal_analysis(model: BridgeModel) -> tuple[FloatArray, FloatArray]:
    """Circular frequencies ω_n (ascending) and mass-normalised modes of a bridge model (cached)."""

    def build() -> tuple[FloatArray, FloatArray]:
        omega2, modes = linalg.eigh(np.asarray(model.stiffness, float), np.diag(np.asarray(model.masses, float)))
        if omega2[0] <= 0:
            msg = "bridge model: the stiffness matrix is not positive definite; the structure is a mechanism"
            raise ModelError(msg)
        return np.sqrt(omega2), modes

    return _cached(model, ("modes",), build)  # type: ignore[return-value]


@dataclass(frozen=True, eq=False)
class CrossingOperators:
    """Everything the loop and the recovery need from the bridge for one crossing grid (speed-independent):
    positions (S, c); Q (S, c, n); H (S, c, c); A (k, n); B and e per contact, (c, S, k)."""

    positions: FloatArray
    q_all: FloatArray
    h_all: FloatArray
    amat: FloatArray
    bmat: FloatArray
    emat: FloatArray


def crossing_operators(
    model: BridgeModel, offsets: FloatArray, tracks: np.ndarray, n_cross: int, n_total: int
) -> CrossingOperators:
    """Influence operators at the exact positions x = s·ℓ_b/N − offset, s = 0 … n_total (cached per model).

    Positions depend on N and the vehicle's geometry only, not on its speed,
    weight or springs, so a parametric sweep evaluates them once.
    """
    key = ("operators", n_cross, n_total, tuple(np.asarray(offsets, float)), tuple(np.asarray(tracks, int)))
    return _cached(model, key, lambda: _build_operators(model, offsets, tracks, n_cross, n_total))  # type: ignore[return-value]


def _build_operators(
    model: BridgeModel, offsets: FloatArray, tracks: np.ndarray, n_cross: int, n_total: int
) -> CrossingOperators:
    length = float(model.length)
    front = np.arange(n_total + 1) * (length / n_cross)
    positions = front[:, None] - np.asarray(offsets, float)[None, :]
    q_all, h_all, amat, bmat, emat = model.operators(positions, tracks)
    ops = CrossingOperators(
        positions,
        np.ascontiguousarray(q_all, dtype=float),
        np.ascontiguousarray(h_all, dtype=float),
        np.ascontiguousarray(amat, dtype=float),
        np.ascontiguousarray(np.moveaxis(bmat, -1, 0), dtype=float),
        np.ascontiguousarray(np.moveaxis(emat, -1, 0), dtype=float),
    )
    for arr in (ops.positions, ops.q_all, ops.h_all, ops.amat, ops.bmat, ops.emat):
        arr.flags.writeable = False
    return ops


def _largest_flexibility(model: BridgeModel) -> float:
    """max |K⁻¹|: the deflection scale of a unit load, for the divergence check (cached)."""
    return _cached(model, ("flexibility",), lambda: float(np.abs(np.linalg.inv(np.asarray(model.stiffness, float))).max()))  # type: ignore[return-value]


def _static_envelope(model: BridgeModel, vehicle: VehicleSystem, travel: float) -> tuple[FloatArray, FloatArray] | None:
    """Exact static extremes of models whose influence lines break at known points (the truss's
    floor beams): the static effects with each contact in turn at each break point."""
    breaks = getattr(model, "static_breakpoints", None)
    if breaks is None:
        return None
    # the influence at those positions depends on the vehicle's geometry only: once per batch
    def build() -> FloatArray:
        fronts = (np.asarray(breaks(), float)[:, None] + vehicle.offsets[None, :]).ravel()
        fronts = np.unique(fronts[(fronts >= 0) & (fronts <= travel + 1e-9)])
        positions = fronts[:, None] - vehicle.offsets[None, :]
        return model.operators(positions, vehicle.tracks)[-1]

    key = ("envelope", round(travel, 9), tuple(vehicle.offsets.tolist()), tuple(vehicle.tracks.tolist()))
    emat = _cached(model, key, build)
    static = np.einsum("skc,c->sk", emat, vehicle.static_loads)
    return static.max(axis=0), static.min(axis=0)


def _profile_values(profile: Profile, x: FloatArray) -> FloatArray:
    """Road profile d(x) [length, up +] at positions x; zero if none."""
    if profile is None:
        return np.zeros_like(x)
    if callable(profile):
        d = np.asarray(profile(x), dtype=float)
        if d.shape != x.shape or not np.all(np.isfinite(d)):
            msg = "road profile: the function must return finite values of the shape of its argument"
            raise ModelError(msg)
        return d
    xs, ds = (np.asarray(v, dtype=float) for v in profile)
    if xs.ndim != 1 or xs.shape != ds.shape or xs.size < 2 or np.any(np.diff(xs) <= 0):
        msg = "road profile table: expected two equal-length columns, x increasing, at least two rows"
        raise ModelError(msg)
    return np.interp(x, xs, ds)


def _shortest_period_bound(dyn: BridgeDynamics, veh: VehicleSystem) -> float:
    """A lower bound of the coupled system's shortest period (Weyl: λ_max(A+B) ≤ λ_max(A) + λ_max(B))."""
    lam_b = float((2 * np.pi / dyn.periods[-1]) ** 2)
    mass = veh.mass
    diagonal = not np.any(mass - np.diag(np.diagonal(mass)))
    mv_min = float(np.diagonal(mass).min() if diagonal else np.linalg.eigvalsh(mass).min())
    lam_c = float(veh.tire_stiffness.sum()) * (1 / float(dyn.masses.min()) + 1 / mv_min)
    kv = veh.stiffness
    lam_v = float(linalg.eigvalsh(kv, veh.mass).max()) if np.any(kv) else 0.0
    return 2 * np.pi / math.sqrt(lam_b + lam_c + lam_v)


def _coupled_shortest_period(
    dyn: BridgeDynamics, veh: VehicleSystem, q_all: FloatArray, h_all: FloatArray
) -> tuple[float, int]:
    """Shortest period of the coupled system at sampled steps, and the step where it is shortest."""
    steps = np.unique(np.linspace(0, q_all.shape[0] - 1, 41).astype(int))
    best, where = math.inf, 0
    mass = linalg.block_diag(np.diag(dyn.masses), veh.mass)
    for s in steps:
        qm, hd = q_all[s], np.diagonal(h_all[s])
        k_eff = veh.tire_stiffness / (1 + veh.tire_stiffness * hd)
        top = np.hstack([dyn.stiffness + qm.T @ (k_eff[:, None] * qm), -qm.T @ (k_eff[:, None] * veh.contact_map)])
        bottom = np.hstack(
            [-veh.contact_map.T @ (k_eff[:, None] * qm), veh.stiffness + veh.contact_map.T @ (k_eff[:, None] * veh.contact_map)]
        )
        kc = np.vstack([top, bottom])
        lam = float(linalg.eigvalsh(kc, mass).max())
        period = 2 * np.pi / math.sqrt(lam) if lam > 0 else math.inf
        if period < best:
            best, where = period, int(s)
    return best, where


def crossing_steps(n_cross: int, length: float, tail: float) -> int:
    """Steps until the last contact, ``tail`` behind the first, is at or past the far end
    of a bridge of ``length`` crossed in ``n_cross`` steps by the first."""
    return n_cross + math.ceil(n_cross * tail / length - 1e-9)


def stability_limit(beta: float) -> float:
    """Largest Δt/T for which Newmark (γ = 1/2) is stable: √(1/(1/4 − β))/(2π); inf for β ≥ 1/4."""
    if beta >= 0.25:
        return math.inf
    return 1.0 / math.sqrt(0.25 - beta) / (2 * np.pi)


def simulate_crossing(
    model: BridgeModel,
    vehicle: VehicleSystem,
    speed: float,
    settings: Settings | None = None,
    profile: Profile = None,
) -> CrossingResult:
    """Integrate one crossing at constant ``speed`` [length/time]; see the module docstring."""
    settings = settings or Settings()
    if not (speed > 0 and math.isfinite(speed)):
        msg = f"speed V: found {speed}; expected a positive speed"
        raise ModelError(msg)
    dyn = BridgeDynamics.build(model, settings)
    length = float(model.length)
    beta = settings.newmark_beta
    t_bound = _shortest_period_bound(dyn, vehicle)
    if settings.steps is None:
        dt_target = t_bound / settings.steps_per_period
        n_cross = max(2, math.ceil(length / (speed * dt_target)))
    else:
        n_cross = int(settings.steps)
    dx = length / n_cross
    dt = dx / speed
    tail = vehicle.total_length
    n_total = crossing_steps(n_cross, length, tail)
    n_total += math.ceil(settings.free_vibration * dyn.periods[0] / dt - 1e-9)

    s_idx = np.arange(n_total + 1)
    front = s_idx * dx
    ops = crossing_operators(model, vehicle.offsets, vehicle.tracks, n_cross, n_total)
    positions, q_all, h_all = ops.positions, ops.q_all, ops.h_all

    limit = stability_limit(beta)
    if dt > limit * t_bound:
        t_min, at = _coupled_shortest_period(dyn, vehicle, q_all, h_all)
        if dt > limit * t_min:
            msg = (
                f"time step Δt = {dt:.4g} is beyond the stability limit of Newmark's method with β = {beta:.4g}: "
                f"Δt/T must stay below {limit:.3f}, and the shortest period of the coupled system is "
                f"T = {t_min:.4g} (at step {at}), so Δt/T = {dt / t_min:.3f}; "
                f"use at least {math.ceil(length / (speed * limit * t_min))} steps, or β = 1/4"
            )
            raise SolverError(msg)

    d_all = np.ascontiguousarray(_profile_values(profile, positions))
    ib = 1.0 / (beta * dt * dt)
    ig = _GAMMA / (beta * dt)
    keff_inv = dyn.effective_inverse(ib, ig)
    kveff = vehicle.stiffness + vehicle.mass * ib + vehicle.damping * ig
    if kveff.shape == (1, 1):
        kveff_inv = 1.0 / kveff
    else:
        kveff_inv = np.linalg.inv(kveff)

    # Initial state of the contacts (Art. 9.3, 13).
    kt, ks, flim = vehicle.tire_stiffness, vehicle.suspension_stiffness, vehicle.friction_limit
    s0, f0 = vehicle.initial_spring_force, vehicle.initial_friction
    finite_ks = np.isfinite(ks)
    us0 = np.where(finite_ks, (s0 - f0) / np.where(finite_ks, ks, 1.0), 0.0)
    u0 = s0 / kt + us0
    with np.errstate(invalid="ignore"):
        uu0 = np.where(np.isfinite(flim), u0 + (flim - f0) / kt, np.inf)
        ul0 = np.where(np.isfinite(flim), u0 - (flim + f0) / kt, -np.inf)
    law = np.full(vehicle.contacts, newmark.LAW_SEED if settings.friction_rule == "seed" else newmark.LAW_EXACT)
    if settings.friction_rule == "seed" and (np.any(vehicle.tire_damping) or np.any(vehicle.suspension_damping)):
        msg = "friction_rule: found seed with tire or suspension dampers; the seed's rule has none, use friction_rule exact"
        raise ModelError(msg)
    target = u0 - d_all[0]
    if vehicle.contact_map_is_identity:
        q0 = target.copy()
    else:
        q0 = linalg.lstsq(vehicle.contact_map, target)[0]
    nb = dyn.masses.size
    scale = float(np.abs(vehicle.static_loads).sum()) * _largest_flexibility(model)
    y, v, a, _q, p, s_hist, u_hist, mode, status, stopped = newmark.integrate(
        dt,
        beta,
        _GAMMA,
        dyn.masses,
        np.ascontiguousarray(dyn.damping),
        np.ascontiguousarray(dyn.stiffness),
        np.ascontiguousarray(keff_inv),
        np.ascontiguousarray(vehicle.mass, dtype=float),
        np.ascontiguousarray(vehicle.damping, dtype=float),
        np.ascontiguousarray(vehicle.stiffness, dtype=float),
        np.ascontiguousarray(kveff_inv),
        np.ascontiguousarray(vehicle.contact_map, dtype=float),
        q_all,
        h_all,
        d_all,
        np.ascontiguousarray(vehicle.unsprung_masses, dtype=float),
        np.ascontiguousarray(vehicle.static_loads, dtype=float),
        np.ascontiguousarray(kt, dtype=float),
        np.ascontiguousarray(ks, dtype=float),
        np.ascontiguousarray(flim, dtype=float),
        np.ascontiguousarray(vehicle.tire_damping, dtype=float),
        np.ascontiguousarray(vehicle.suspension_damping, dtype=float),
        law.astype(np.int64),
        np.zeros(nb),
        np.zeros(nb),
        np.ascontiguousarray(q0, dtype=float),
        np.ascontiguousarray(vehicle.initial_velocity, dtype=float),
        np.ascontiguousarray(s0, dtype=float),
        np.ascontiguousarray(us0, dtype=float),
        np.ascontiguousarray(uu0, dtype=float),
        np.ascontiguousarray(ul0, dtype=float),
        1e6 * scale,
    )
    if status != newmark.STATUS_OK:
        msg = (
            f"the integration diverged at step {stopped} of {n_total} (Δt = {dt:.4g}, β = {beta:.4g}): "
            f"deflections passed 10⁶ times the static scale; use more steps or β = 1/4"
        )
        raise SolverError(msg)

    envelope = _static_envelope(model, vehicle, n_total * dx)
    dynamic = y @ ops.amat.T
    static = np.zeros_like(dynamic)
    for i, p_st in enumerate(vehicle.static_loads.tolist()):
        dynamic += ops.bmat[i] * p[:, i : i + 1]
        static += ops.emat[i] * p_st
    return CrossingResult(
        effects=tuple(model.effects),
        time=s_idx * dt,
        front_position=front,
        bridge_length=length,
        steps=n_cross,
        time_step=dt,
        speed=speed,
        sampling=settings.sampling,
        dynamic=dynamic,
        static=static,
        interaction=p,
        static_loads=np.asarray(vehicle.static_loads, dtype=float),
        spring_force=s_hist,
        shortening=u_hist,
        slip=mode,
        nodal_deflection=y,
        nodal_velocity=v,
        nodal_acceleration=a,
        periods=dyn.periods,
        masses=dyn.masses,
        stiffness=dyn.stiffness,
        static_envelope=envelope,
    )
