"""Continuous beams: lumped masses, exact distributed flexibility (seed Art. 4.1, 6.1, 7, 8).

The beam is any number of spans with pinned supports at the span ends (either
outer end may be free: a cantilever), flexural rigidity ``EI`` and mass per
length ``ρ`` uniform within each span. Each span is divided into equal panels;
a mass sits at every panel node that is not a support, made of the half panels
on either side (the half panel next to a support goes into the support).

Statics are exact for the Euler-Bernoulli beam: the beam is meshed into
Hermite cubic elements with nodes at every panel node and every output
section, which reproduces the continuous beam's deflections and moments
exactly; a load between mesh nodes adds the fixed-fixed element's local
solution. The stiffness on the mass DOFs is the inverse of the continuous
beam's flexibility between them, as the seed's Lin moment distribution
computes it (Art. 7). Units are any consistent set.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
import numpy as np
from scipy import linalg

from studytool.bridges.base import Effect, FloatArray, OperatorViews
from studytool.errors import ModelError

_MERGE_TOL = 1e-9  # relative: mesh points closer than this (× length) are one node
_KIND_CODES = {"deflection": 0, "moment": 1, "shear": 2, "reaction": 3}


def _as_tuple(value: float | tuple[float, ...] | list[float], count: int, name: str) -> tuple[float, ...]:
    values = (float(value),) * count if np.isscalar(value) else tuple(float(v) for v in value)  # type: ignore[arg-type]
    if len(values) != count:
        msg = f"{name}: found {len(values)} values for {count} spans; give one value or one per span"
        raise ModelError(msg)
    return values


@dataclass(frozen=True)
class ContinuousBeam:
    """A continuous beam: spans ``span_lengths`` [length], ``flexural_rigidity`` EI
    [force·length²] and ``mass_per_length`` ρ [mass/length] per span (or one value
    for all), ``panels`` per span, free (cantilever) outer ends by flag, and the
    output ``sections`` (default: mid-span deflection and moment of every span,
    moments over interior supports, every reaction)."""

    span_lengths: tuple[float, ...]
    panels: tuple[int, ...]
    flexural_rigidity: float | tuple[float, ...] = 1.0
    mass_per_length: float | tuple[float, ...] = 1.0
    free_left: bool = False
    free_right: bool = False
    sections: tuple[Effect, ...] = field(default=())

    def __post_init__(self) -> None:
        n = len(self.span_lengths)
        if n == 0:
            msg = "span_lengths: found no spans; expected at least one positive length"
            raise ModelError(msg)
        if len(self.panels) != n:
            msg = f"panels: found {len(self.panels)} values for {n} spans; expected one per span"
            raise ModelError(msg)
        for i, (length, p) in enumerate(zip(self.span_lengths, self.panels, strict=True)):
            if not length > 0:
                msg = f"span {i + 1} length: found {length}; expected a positive length"
                raise ModelError(msg)
            if int(p) != p or p < 1:
                msg = f"span {i + 1} panels: found {p}; expected a whole number of panels, 1 or more"
                raise ModelError(msg)
        for name in ("flexural_rigidity", "mass_per_length"):
            for i, v in enumerate(_as_tuple(getattr(self, name), n, name)):
                if not v > 0:
                    msg = f"span {i + 1} {name}: found {v}; expected a positive value"
                    raise ModelError(msg)
        supports = n + 1 - int(self.free_left) - int(self.free_right)
        if supports < 2 and not (n == 1 and supports == 1):
            msg = "supports: the beam is a mechanism; keep at least two supports, or one span with one end free"
            raise ModelError(msg)
        if n == 1 and self.free_left and self.free_right:
            msg = "supports: a single span with both ends free has no support; fix at least one end"
            raise ModelError(msg)

    @classmethod
    def three_span(
        cls,
        span_ratio: float = 0.8,
        side_panels: int = 3,
        center_panels: int = 4,
        center_span: float = 1.0,
        flexural_rigidity: float = 1.0,
        mass_per_length: float = 1.0,
    ) -> ContinuousBeam:
        """The seed's bridge: spans a·L, L, a·L with the sections of Fig. 7
        (D1, M1, D4, M4 at 0.42·aL from the end supports; Dc, Mc at mid-span;
        M2, M3 over the piers, hogging; R1-R4)."""
        a, length = span_ratio, center_span
        if not a > 0:
            msg = f"span_ratio a: found {a}; expected a positive ratio of side to centre span"
            raise ModelError(msg)
        total = (1 + 2 * a) * length
        x1, xc = 0.42 * a * length, (a + 0.5) * length
        sections = (
            Effect("D1", "deflection", "deflection", x1),
            Effect("Dc", "deflection", "deflection", xc),
            Effect("D4", "deflection", "deflection", total - x1),
            Effect("M1", "moment", "positive moment", x1),
            Effect("M2", "moment", "negative moment", a * length, sense=-1),
            Effect("Mc", "moment", "positive moment", xc),
            Effect("M3", "moment", "negative moment", (1 + a) * length, sense=-1),
            Effect("M4", "moment", "positive moment", total - x1),
            Effect("R1", "reaction", "reaction", 0.0),
            Effect("R2", "reaction", "reaction", a * length),
            Effect("R3", "reaction", "reaction", (1 + a) * length),
            Effect("R4", "reaction", "reaction", total),
        )
        return cls(
            span_lengths=(a * length, length, a * length),
            panels=(side_panels, center_panels, side_panels),
            flexural_rigidity=flexural_rigidity,
            mass_per_length=mass_per_length,
            sections=sections,
        )

    @classmethod
    def simple_span(
        cls, length: float = 1.0, panels: int = 4, flexural_rigidity: float = 1.0, mass_per_length: float = 1.0
    ) -> ContinuousBeam:
        """A simply supported span with mid-span and quarter-point sections and both reactions."""
        sections = (
            Effect("Dq", "deflection", "deflection", 0.25 * length),
            Effect("Dc", "deflection", "deflection", 0.5 * length),
            Effect("Mq", "moment", "positive moment", 0.25 * length),
            Effect("Mc", "moment", "positive moment", 0.5 * length),
            Effect("R1", "reaction", "reaction", 0.0),
            Effect("R2", "reaction", "reaction", length),
        )
        return cls((length,), (panels,), flexural_rigidity, mass_per_length, sections=sections)

    def default_sections(self) -> tuple[Effect, ...]:
        """Mid-span deflection and moment per span, hogging moments over interior supports, reactions."""
        edges = np.concatenate([[0.0], np.cumsum(self.span_lengths)])
        out: list[Effect] = []
        for i in range(len(self.span_lengths)):
            mid = 0.5 * (edges[i] + edges[i + 1])
            out.append(Effect(f"D{i + 1}m", "deflection", "deflection", mid))
        for i in range(len(self.span_lengths)):
            mid = 0.5 * (edges[i] + edges[i + 1])
            out.append(Effect(f"M{i + 1}m", "moment", "positive moment", mid))
        for k, x in enumerate(self.support_positions):
            if 0 < x < edges[-1]:
                out.append(Effect(f"Ms{k + 1}", "moment", "negative moment", x, sense=-1))
        for k, x in enumerate(self.support_positions):
            out.append(Effect(f"R{k + 1}", "reaction", "reaction", x))
        return tuple(out)

    @property
    def support_positions(self) -> tuple[float, ...]:
        edges = np.concatenate([[0.0], np.cumsum(self.span_lengths)])
        keep = np.ones(edges.size, dtype=bool)
        keep[0] = not self.free_left
        keep[-1] = not self.free_right
        return tuple(float(x) for x in edges[keep])

    def model(self) -> BeamModel:
        """The numeric lumped-mass model (built once per distinct beam and reused)."""
        built = self.__dict__.get("_model")
        if built is None:  # kept on the instance too: hashing the beam for the shared cache costs more than a run
            built = _build_model(self)
            object.__setattr__(self, "_model", built)
        return built


@lru_cache(maxsize=64)
def _build_model(beam: ContinuousBeam) -> BeamModel:
    return BeamModel(beam)


class BeamModel(OperatorViews):
    """The built lumped-mass beam: masses, stiffness and vectorised influence functions.

    Attributes: ``length`` (total), ``dof_positions`` x_r of the masses,
    ``masses`` m_r, ``stiffness`` K = F⁻¹ on the mass DOFs, ``flexibility`` F,
    ``effects`` (the output sections).
    """

    def __init__(self, beam: ContinuousBeam) -> None:
        self.beam = beam
        nspan = len(beam.span_lengths)
        ei = _as_tuple(beam.flexural_rigidity, nspan, "flexural_rigidity")
        rho = _as_tuple(beam.mass_per_length, nspan, "mass_per_length")
        edges = np.concatenate([[0.0], np.cumsum(beam.span_lengths)])
        self.length = float(edges[-1])
        tol = _MERGE_TOL * self.length
        self.effects: tuple[Effect, ...] = beam.sections or beam.default_sections()
        for eff in self.effects:
            if eff.kind not in ("deflection", "moment", "reaction", "shear"):
                msg = f"section {eff.name}: found kind {eff.kind!r}; expected deflection, moment, reaction or shear"
                raise ModelError(msg)
            if not -tol <= eff.position <= self.length + tol:
                msg = (
                    f"section {eff.name}: found position {eff.position:g}; "
                    f"expected a point on the beam, 0 to {self.length:g}"
                )
                raise ModelError(msg)

        # Panel nodes with their lumped masses.
        panel_x: list[float] = []
        panel_m: list[float] = []
        for i in range(nspan):
            h = beam.span_lengths[i] / beam.panels[i]
            for j in range(beam.panels[i] + 1):
                x = edges[i] + j * h
                m = 0.5 * rho[i] * h * ((j > 0) + (j < beam.panels[i]))
                if panel_x and abs(panel_x[-1] - x) <= tol:
                    panel_m[-1] += m
                else:
                    panel_x.append(x)
                    panel_m.append(m)
        supports = np.array(beam.support_positions)
        px = np.array(panel_x)
        is_support = np.abs(px[:, None] - supports[None, :]).min(axis=1) <= tol
        self.dof_positions: FloatArray = px[~is_support]
        self.masses: FloatArray = np.array(panel_m)[~is_support]

        # Mesh: panel nodes plus section points.
        pts = sorted(set(panel_x) | {e.position for e in self.effects if e.kind != "reaction"})
        mesh: list[float] = []
        for x in pts:
            if not mesh or x - mesh[-1] > tol:
                mesh.append(float(x))
        self.mesh_x = np.array(mesh)
        nn = self.mesh_x.size
        self._elem_len = np.diff(self.mesh_x)
        mids = 0.5 * (self.mesh_x[:-1] + self.mesh_x[1:])
        span_of_elem = np.clip(np.searchsorted(edges, mids) - 1, 0, nspan - 1)
        self._elem_ei = np.array(ei)[span_of_elem]

        # Element stiffness matrices (w_a, θ_a, w_b, θ_b), assembled in two passes (even and odd
        # elements) so that no two elements of one pass share a node.
        h = self._elem_len
        one, hh = np.ones_like(h), h * h
        ke = (self._elem_ei / h**3)[:, None, None] * np.stack([
            np.stack([12 * one, 6 * h, -12 * one, 6 * h], axis=-1),
            np.stack([6 * h, 4 * hh, -6 * h, 2 * hh], axis=-1),
            np.stack([-12 * one, -6 * h, 12 * one, -6 * h], axis=-1),
            np.stack([6 * h, 2 * hh, -6 * h, 4 * hh], axis=-1),
        ], axis=1)  # fmt: skip
        idx = 2 * np.arange(h.size)[:, None] + np.arange(4)[None, :]
        k_all = np.zeros((2 * nn, 2 * nn))
        for part in (slice(0, None, 2), slice(1, None, 2)):
            k_all[idx[part][:, :, None], idx[part][:, None, :]] += ke[part]
        self._k_all = k_all
        self._support_nodes = _nearest(self.mesh_x, supports)
        free_mask = np.ones(2 * nn, dtype=bool)
        free_mask[2 * self._support_nodes] = False
        free = np.flatnonzero(free_mask)
        self._free = free
        try:
            self._kinv = np.linalg.inv(k_all[np.ix_(free, free)])
        except np.linalg.LinAlgError as exc:  # pragma: no cover - guarded by the support check above
            msg = "the beam is geometrically unstable; add a support"
            raise ModelError(msg) from exc
        # Embed the inverse in all DOFs (zero rows/cols at the fixed ones).
        kinv_all = np.zeros((2 * nn, 2 * nn))
        kinv_all[np.ix_(free, free)] = self._kinv
        self._kinv_all = kinv_all
        self._dof_nodes = _nearest(self.mesh_x, self.dof_positions)
        w_dofs = 2 * self._dof_nodes
        self.flexibility: FloatArray = kinv_all[np.ix_(w_dofs, w_dofs)]
        self.stiffness: FloatArray = np.linalg.inv(self.flexibility)
        self.stiffness = 0.5 * (self.stiffness + self.stiffness.T)

        # Each effect as a functional c·D (D: all mesh DOFs) plus a local term.
        k_eff = len(self.effects)
        self._effect_rows = np.zeros((k_eff, 2 * nn))
        self._effect_elem = np.full(k_eff, -1)
        self._effect_xi = np.zeros(k_eff)
        self._reaction_dof = np.full(k_eff, -1)
        self._effect_kind = np.array([_KIND_CODES[eff.kind] for eff in self.effects], dtype=int)
        positions = np.array([eff.position for eff in self.effects], dtype=float)
        reaction = self._effect_kind == _KIND_CODES["reaction"]
        if reaction.any():
            at = positions[reaction]
            nodes = _nearest(self.mesh_x, at)
            ok = np.isin(nodes, self._support_nodes) & (np.abs(self.mesh_x[nodes] - at) <= tol)
            if not ok.all():
                bad = [eff for eff in self.effects if eff.kind == "reaction"][int(np.flatnonzero(~ok)[0])]
                msg = f"section {bad.name}: found a reaction at x = {bad.position:g}; expected a support position"
                raise ModelError(msg)
            self._effect_rows[reaction] = -k_all[2 * nodes]
            self._reaction_dof[reaction] = 2 * nodes
        sec = np.flatnonzero(~reaction)
        if sec.size:
            e, xi = self._locate(positions[sec])
            he, eie, kind = self._elem_len[e], self._elem_ei[e], self._effect_kind[sec]
            vals = np.where(
                (kind == _KIND_CODES["deflection"])[:, None],
                _hermite(xi, he),
                np.where(
                    (kind == _KIND_CODES["moment"])[:, None],
                    -eie[:, None] * _hermite_dd(xi, he),
                    -eie[:, None] * _hermite_ddd(he),  # shear V = dM/dx = −EI w‴
                ),
            )
            self._effect_elem[sec] = e
            self._effect_xi[sec] = xi
            self._effect_rows[sec[:, None], 2 * e[:, None] + np.arange(4)[None, :]] = vals
        # Every linear map of the loads as rows over the mesh DOFs, so that a unit load, whose
        # consistent load vector f(x) has four entries, needs four rows of each: with d = f K⁻¹,
        # g(x) = f G (deflections of the masses), Q(x) = g K = f (G K), e(x) = f (K⁻¹ Cᵀ + R) + local
        # (C the effect functionals, R picks the support's own load for a reaction), and
        # B(x) = e(x) − Q(x) e_n = f (K⁻¹ Cᵀ + R − G K e_n) + local, e_n the influence at the masses.
        reaction_pick = np.zeros((2 * nn, k_eff))
        has_r = self._reaction_dof >= 0
        reaction_pick[self._reaction_dof[has_r], np.flatnonzero(has_r)] = 1.0
        self._g_rows = np.ascontiguousarray(kinv_all[:, w_dofs])
        self._q_rows = self._g_rows @ self.stiffness
        self._e_rows = kinv_all @ self._effect_rows.T + reaction_pick
        self._node_influence = self.static_influence(self.dof_positions)  # (n, k)
        self._b_rows = self._e_rows - self._q_rows @ self._node_influence
        self._amat = self._node_influence.T @ self.stiffness

    # ------------------------------------------------------------------ geometry
    def _locate(self, x: FloatArray) -> tuple[np.ndarray, FloatArray]:
        """Element index and local coordinate ξ ∈ [0, 1] of positions on the beam."""
        e = np.clip(np.searchsorted(self.mesh_x, x, side="right") - 1, 0, self._elem_len.size - 1)
        xi = (x - self.mesh_x[e]) / self._elem_len[e]
        return e, np.clip(xi, 0.0, 1.0)

    def _load_vectors(self, x: FloatArray) -> tuple[FloatArray, np.ndarray, np.ndarray, FloatArray, np.ndarray]:
        """The four nonzero entries of the consistent load vector of a unit load at each x and their
        DOFs, (len(x), 4) each (zero off the beam), with the element and ξ of each load."""
        x = np.asarray(x, dtype=float).ravel()
        tol = _MERGE_TOL * self.length
        on = (x >= -tol) & (x <= self.length + tol)
        e, xi = self._locate(np.clip(x, 0.0, self.length))
        vals = _hermite(xi, self._elem_len[e]) * on[:, None]
        cols = 2 * e[:, None] + np.arange(4)[None, :]
        return vals, cols, e, xi, on

    # --------------------------------------------------------------- influence
    def nodal_deflections(self, x: FloatArray) -> FloatArray:
        """g(x): deflections of the mass DOFs under a unit load at each x, (len(x), n)."""
        vals, cols, *_ = self._load_vectors(x)
        return _apply(vals, cols, self._g_rows)

    def operators(
        self, positions: FloatArray, tracks: np.ndarray | None = None
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
        """Q (..., c, n), H (..., c, c), A (k, n), B (..., k, c) and e (..., k, c) in one pass.

        Q = K g(x); H = δ(xᵢ, xⱼ) − g(xᵢ)ᵀ K g(xⱼ); with nodal forces f = K y − Qᵀ P
        on the massless beam, E = e_nᵀ f + e(x)·P, so A = e_nᵀ K and B = e(x) − e_nᵀ Q(x)ᵀ.
        """
        pos = np.asarray(positions, dtype=float)
        shape = pos.shape
        c = shape[-1] if pos.ndim else 1
        vals, cols, e, xi, on = self._load_vectors(pos.reshape(-1))
        g = _apply(vals, cols, self._g_rows)
        q = _apply(vals, cols, self._q_rows)
        local = self._local_effects(e, xi, on)
        e_x = _apply(vals, cols, self._e_rows) + local
        b = _apply(vals, cols, self._b_rows) + local
        # δ(xᵢ, xⱼ) = f(xᵢ) K⁻¹ f(xⱼ) over contact pairs of the same time step, plus the element's
        # own solution when both loads are in one element.
        v3, c3 = vals.reshape(-1, c, 4), cols.reshape(-1, c, 4)
        block = self._kinv_all[c3[:, :, None, :, None], c3[:, None, :, None, :]]  # (S, c, c, 4, 4)
        delta = np.einsum("sia,sijab,sjb->sij", v3, block, v3)
        e3, xi3, on3 = e.reshape(-1, c), xi.reshape(-1, c), on.reshape(-1, c)
        same = (e3[:, :, None] == e3[:, None, :]) & on3[:, :, None] & on3[:, None, :]
        if same.any():
            h = self._elem_len[e3]
            local_pair = _fixed_fixed_deflection(
                xi3[:, :, None], xi3[:, None, :], h[:, :, None], self._elem_ei[e3][:, :, None]
            )
            delta = delta + np.where(same, local_pair, 0.0)
        hmat = delta - np.einsum("sik,sjk->sij", q.reshape(-1, c, q.shape[1]), g.reshape(-1, c, g.shape[1]))
        k = e_x.shape[1]
        b = np.moveaxis(b.reshape(-1, c, k), 1, 2).reshape(*shape[:-1], k, c)
        e_x = np.moveaxis(e_x.reshape(-1, c, k), 1, 2).reshape(*shape[:-1], k, c)
        return q.reshape(*shape, -1), hmat.reshape(*shape, c), self._amat, b, e_x

    def static_influence(self, x: FloatArray) -> FloatArray:
        """e(x): every effect under a unit load at each x, (len(x), k)."""
        vals, cols, e, xi, on = self._load_vectors(x)
        return _apply(vals, cols, self._e_rows) + self._local_effects(e, xi, on)

    def _local_effects(self, e: np.ndarray, xi: FloatArray, on: np.ndarray) -> FloatArray:
        """The fixed-fixed element's own solution at each section for loads in its element, (len(e), k)."""
        out = np.zeros((e.size, self._effect_elem.size))
        rows, cols = np.nonzero((e[:, None] == self._effect_elem[None, :]) & on[:, None])
        if rows.size:
            elem, kind = self._effect_elem[cols], self._effect_kind[cols]
            xp, xa, h = self._effect_xi[cols], xi[rows], self._elem_len[elem]
            out[rows, cols] = np.where(
                kind == _KIND_CODES["deflection"],
                _fixed_fixed_deflection(xp, xa, h, self._elem_ei[elem]),
                np.where(kind == _KIND_CODES["moment"], _fixed_fixed_moment(xp, xa, h), _fixed_fixed_shear(xp, xa, h)),
            )
        return out

    # ----------------------------------------------------------------- dynamics
    def natural_modes(self) -> tuple[FloatArray, FloatArray]:
        """Natural periods T_n (ascending order of mode, descending T) and mass-normalised modes (n, modes)."""
        omega2, modes = linalg.eigh(self.stiffness, np.diag(self.masses))
        return 2 * np.pi / np.sqrt(omega2), modes


def _hermite(xi: FloatArray, h: FloatArray | float) -> FloatArray:
    """Cubic Hermite shape functions (w_a, θ_a, w_b, θ_b) at ξ, (len(ξ), 4)."""
    xi = np.asarray(xi, dtype=float)
    h = np.broadcast_to(np.asarray(h, dtype=float), xi.shape)
    x2, x3 = xi * xi, xi * xi * xi
    return np.stack([1 - 3 * x2 + 2 * x3, h * (xi - 2 * x2 + x3), 3 * x2 - 2 * x3, h * (x3 - x2)], axis=-1)


def _hermite_dd(xi: FloatArray, h: float) -> FloatArray:
    """Second x-derivatives of the Hermite shape functions, (len(ξ), 4)."""
    xi = np.asarray(xi, dtype=float)
    return np.stack([(-6 + 12 * xi) / h**2, (-4 + 6 * xi) / h, (6 - 12 * xi) / h**2, (-2 + 6 * xi) / h], axis=-1)


def _hermite_ddd(h: FloatArray | float) -> FloatArray:
    """Third x-derivatives of the Hermite shape functions (constant in the element), (..., 4)."""
    h = np.asarray(h, dtype=float)
    return np.stack([12 / h**3, 6 / h**2, -12 / h**3, 6 / h**2], axis=-1)


def _apply(vals: FloatArray, cols: np.ndarray, rows: FloatArray) -> FloatArray:
    """f @ rows for load vectors f given by their four nonzero entries ``vals`` at DOFs ``cols``."""
    return np.einsum("ma,mak->mk", vals, rows[cols])


def _nearest(grid: FloatArray, x: FloatArray) -> np.ndarray:
    """Index of the grid point nearest to each x."""
    return np.argmin(np.abs(np.asarray(grid)[None, :] - np.asarray(x, dtype=float)[:, None]), axis=1)


def _fixed_fixed_deflection(xp: FloatArray, xa: FloatArray, h: FloatArray, ei: FloatArray) -> FloatArray:
    """Deflection at ξ_p of a fixed-fixed element under a unit load at ξ_a."""
    xp, xa = np.broadcast_arrays(np.asarray(xp, float), np.asarray(xa, float))
    left = xp <= xa
    a = np.where(left, xa, 1 - xa)
    x = np.where(left, xp, 1 - xp)
    b = 1 - a
    return h**3 * b * b * x * x * (3 * a - x * (3 * a + b)) / (6 * ei)


def _fixed_fixed_moment(xp: float, xa: FloatArray, h: float) -> FloatArray:
    """Sagging moment at ξ_p of a fixed-fixed element under a unit load at ξ_a."""
    a, b = xa, 1 - xa
    ra = b * b * (3 * a + b)
    return h * (-a * b * b + ra * xp - np.maximum(xp - a, 0.0))


def _fixed_fixed_shear(xp: float, xa: FloatArray, h: float) -> FloatArray:
    """Shear (dM/dx) at ξ_p of a fixed-fixed element under a unit load at ξ_a (left of the load +)."""
    a, b = xa, 1 - xa
    ra = b * b * (3 * a + b)
    return ra - (xp > a).astype(float)


def continuous_beam_periods(beam: ContinuousBeam, modes: int = 4, panels_per_span: int = 40) -> FloatArray:
    """Periods of the distributed-mass beam, from a fine lumped model (converged to about 1e-5)."""
    total = sum(beam.span_lengths)
    nspan = len(beam.span_lengths)
    panels = tuple(max(4, round(panels_per_span * nspan * s / total)) for s in beam.span_lengths)
    fine = ContinuousBeam(
        beam.span_lengths,
        panels,
        beam.flexural_rigidity,
        beam.mass_per_length,
        beam.free_left,
        beam.free_right,
        sections=beam.sections,
    )
    periods, _ = fine.model().natural_modes()
    return periods[:modes]
