"""Named examples: the seed's reference case (Huang & Veletsos 1960, Art. 16-17)."""

from __future__ import annotations

from studytool.bridges.beam import ContinuousBeam
from studytool.parametric import SeedLoading, simulate
from studytool.solver.results import CrossingResult
from studytool.verify import SEED_ORDER, TABLE_6

# 64-80-64 ft I-beam bridge (Table 3: W_b = 383 kips, f_b = 3.7 Hz) and an H20-S16 truck.
REFERENCE_SPAN_FT = 80.0
REFERENCE_FREQUENCY_HZ = 3.7


def seed_reference_run() -> CrossingResult:
    """Three spans 0.8L-L-0.8L, 7 masses, single axle, α = 0.15, W/W_b = 0.175, f_v/f_b = 1,
    μ = ∞, no damping, N = 600, β = 1/6, maxima every N/100 steps."""
    return simulate(
        ContinuousBeam.three_span(span_ratio=0.8, side_panels=3, center_panels=4),
        SeedLoading.single_axle(frequency_ratio=1.0),
        speed_parameter=0.15,
        weight_ratio=0.175,
        steps=600,
        newmark_beta=1 / 6,
        sampling=6,
        friction_rule="seed",
    )


def seed_reference_case() -> str:
    """The reference case's amplification factors beside the seed's Table 6, as text."""
    res = seed_reference_run()
    mx = res.maxima()
    seed = dict(zip(SEED_ORDER, TABLE_6[(3, 4)], strict=True))
    speed_mph = 2 * 0.15 * REFERENCE_SPAN_FT * REFERENCE_FREQUENCY_HZ * 3600 / 5280
    lines = [
        "studytool — the seed's reference case (Huang & Veletsos 1960, Art. 16, Table 6)",
        "three-span continuous beam 0.8L–L–0.8L, 7 lumped masses; single sprung axle",
        "α = 0.15, W/W_b = 0.175, f_v/f_b = 1, μ = ∞, c/c_cr = 0; N = 600, β = 1/6",
        f"(a 64-80-64 ft bridge with f_b = {REFERENCE_FREQUENCY_HZ} Hz crossed at about {speed_mph:.0f} mph)",
        "",
        f"{'effect':<8}{'A.F.':>8}{'ξ':>7}   {'seed A.F.':>9}{'seed ξ':>8}",
    ]
    p_af = res.interaction_amplification()[0]
    lines.append(f"{'P':<8}{p_af:>8.3f}{res.interaction_xi()[0]:>7.2f}   {'':>9}{'':>8}")
    for name in SEED_ORDER:
        af, xi = seed[name]
        m = mx[name]
        lines.append(f"{name:<8}{m.amplification_factor:>8.3f}{m.xi:>7.2f}   {af:>9.3f}{xi:>8.2f}")
    t_b = res.periods[0]
    lines += [
        "",
        f"T_b = {t_b:.4f} √(ρL⁴/EI) (seed Table 7: 0.503); steps run: {res.time.size - 1}",
        "studytool verify checks these and the seed's other tables.",
    ]
    return "\n".join(lines)


# ------------------------------------------------------------------ the railway truss seed
GRAVITY_IN_S2 = 386.088  # in/s²
FT = 12.0  # in

# Member numbering, end joints and gross areas (in²) of the seed's results (TRUSS_EXAMPLE.md).
TRUSS_MEMBERS = (
    (1, "L0", "U0", 62.5), (2, "L0", "L1", 36.63), (3, "L1", "L2", 36.63), (4, "L2", "L3", 63.51),
    (5, "L3", "L4", 63.51), (6, "L4", "L5", 36.63), (7, "L5", "L6", 36.63), (8, "L1", "U0", 19.34),
    (9, "U0", "L2", 34.25), (10, "L2", "U1", 19.34), (11, "L2", "U2", 30.53), (12, "L3", "U2", 19.34),
    (13, "U2", "L4", 30.53), (14, "L4", "U3", 19.34), (15, "L4", "U4", 34.25), (16, "L5", "U4", 19.34),
    (17, "U4", "L6", 62.5), (18, "U0", "U1", 58.5), (19, "U1", "U2", 58.5), (20, "U2", "U3", 58.5),
    (21, "U3", "U4", 58.5),
)  # fmt: skip


def seed_truss_deck():  # type: ignore[no-untyped-def]
    """The railway truss seed's bridge as reconstructed in TRUSS_EXAMPLE.md (lb, in, s).

    Six 26-ft panels (span 156 ft), height 28.5 ft; E = 29,000 ksi; member weights
    490 lb/ft³ × 1.229 × A × L; floor system 14.65 kip at L1…L5 per truss; trusses at
    18 ft, rails 78.5 in from their truss. The geometry is a reconstruction from the
    seed's data (its figure is missing), fitted to its member forces.
    """
    from studytool.bridges.truss import Member, PlanarTruss, TrussDeck

    panel, height = 26 * FT, 28.5 * FT
    joints = tuple((f"L{i}", panel * i, 0.0) for i in range(7)) + tuple(
        (f"U{j}", panel * (j + 1), height) for j in range(5)
    )
    members = tuple(Member(a, b, area, 29.0e6, number) for number, a, b, area in TRUSS_MEMBERS)
    truss = PlanarTruss(joints, members, pinned="L0", roller="L6")
    return TrussDeck(
        truss=truss,
        floor_joints=tuple(f"L{i}" for i in range(7)),
        truss_spacing=18 * FT,
        rail_offset=78.5,
        unit_weight=490.0 / FT**3,
        detail_factor=1.229,
        floor_weights=tuple((f"L{i}", 14650.0) for i in range(1, 6)),
        gravity=GRAVITY_IN_S2,
        deflections=("L1", "L2", "L3", "L4", "L5"),
        label="single-track railway truss bridge, 6 × 26 ft = 156 ft (seed, reconstructed)",
    )


def seed_rail_car():  # type: ignore[no-untyped-def]
    """The seed's four-axle car (Appendix A; lb·s²/in, lb·in·s², lb/in): 259.9 kip, 32.49 kip a wheel."""
    from studytool.vehicles.rail import RailCar

    return RailCar(
        body_mass=546.0,
        pitch_inertia=1.8e7,
        roll_inertia=1.2e6,
        truck_frame_mass=19.4,
        wheelset_mass=22.1,
        axle_positions=(0.0, 9 * FT, 34 * FT, 43 * FT),
        half_gauge=29.5,
        spring_stiffness=7000.0,
    )


SEED_TRAIN_GAP_IN = 81.5  # last wheel of a car to the first wheel of the next
MPH_IN_S = 5280 * 12 / 3600  # in/s per mph


def seed_truss_run(cars: int = 1, speed_mph: float = 60.0, damping_ratio: float = 0.0, time_step: float = 2.5e-4,
                   newmark_beta: float = 0.25, car=None, *, speed: float | None = None, steps: int | None = None,
                   damping_model: str = "mass", sampling: int = 1, free_vibration: float = 0.0):  # type: ignore[no-untyped-def]  # fmt: skip
    """One crossing of the seed's truss by ``cars`` coupled cars (L0 to L6) at ``speed_mph``
    (or ``speed`` in in/s), with Δt = ``time_step`` (or ``steps`` over the bridge)."""
    import math

    from studytool.solver.simulate import Settings, simulate_crossing
    from studytool.vehicles.rail import train

    deck = seed_truss_deck().model()
    unit = car or seed_rail_car()
    vehicle = train([unit] * cars, SEED_TRAIN_GAP_IN, GRAVITY_IN_S2)
    speed = speed_mph * MPH_IN_S if speed is None else speed
    steps = steps or math.ceil(deck.length / (speed * time_step))
    settings = Settings(steps=steps, newmark_beta=newmark_beta, damping_ratio=damping_ratio, damping_model=damping_model,
                        sampling=sampling, free_vibration=free_vibration)  # fmt: skip
    return simulate_crossing(deck, vehicle, speed, settings)
