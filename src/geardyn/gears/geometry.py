"""Cylindrical involute gear geometry after ISO 21771 (the part the system model needs).

Angles in rad, lengths in m. A gear is described by its normal module and normal
pressure angle; transverse data convert with m_n = m_t cos(beta) and
tan(alpha_n) = tan(alpha_t) cos(beta) (ISO 21771, eqs 1-2).

The tooth form comes from a basic rack (:class:`BasicRack`): addendum h_aP*, dedendum
h_fP* and root radius rho_fP* as multiples of the module. ISO 53 / ISO 21771 define
the rack in the normal plane (multiples of m_n). The thesis (Drača 2006, sec. 2.4,
after Wang) generates the tooth in the transverse plane with multiples of m_t; choose
that with ``BasicRack(plane="transverse")``. The profile shift is x m_n in both cases
(ISO 21771), so the working pressure angle of :func:`pair_geometry` holds for both.
"""

from __future__ import annotations

import functools
import math
import warnings
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq


class GeometryError(ValueError):
    """Gear data that cannot be built or cannot mesh; the message names the gear and the
    quantity."""


class MeshError(GeometryError):
    """Two gears that cannot mesh (modules, pressure angles, hands, centre distance)."""


class GeometryWarning(UserWarning):
    """Undercut, pointed teeth, tip interference, contact ratio below 1."""


def involute(a: float) -> float:
    """inv(a) = tan a - a."""
    return math.tan(a) - a


def inverse_involute(value: float) -> float:
    """The angle a in [0, pi/2) whose involute is ``value``."""
    if value <= 0.0:
        return 0.0
    return brentq(lambda a: involute(a) - value, 0.0, math.pi / 2 - 1e-9, xtol=1e-15)


def normal_from_transverse(m_t: float, alpha_t: float, beta: float) -> tuple[float, float]:
    """(m_n, alpha_n) from transverse module and pressure angle (ISO 21771 eqs 1-2)."""
    return m_t * math.cos(beta), math.atan(math.tan(alpha_t) * math.cos(beta))


@dataclass(frozen=True)
class BasicRack:
    """Basic rack profile (ISO 53 / ISO 21771 sec. 4): coefficients times the module.

    addendum: h_aP* of the rack = addendum of the gear (1.0);
    dedendum: h_fP* of the rack = dedendum of the gear = addendum of the cutter (1.25);
    root_radius: rho_fP* = tip radius of the generating cutter (0.25);
    plane: "normal" (ISO: multiples of m_n, pressure angle alpha_n) or "transverse"
    (multiples of m_t, as the thesis eqs 2.4.1-2.4.13 generate the tooth).
    For a normal-plane rack of a helical gear the profile generator uses the transverse
    section of the rack with the cutter tip rounding approximated by a circle of radius
    rho_fP* m_n (exact for spur gears; the true section is an ellipse).
    """

    addendum: float = 1.0
    dedendum: float = 1.25
    root_radius: float = 0.25
    plane: str = "normal"
    # protuberance of the generating tool (REXS protuberance_amount_factor and
    # protuberance_height_factor, times the module): the tool's flank protrudes by
    # ``protuberance`` (normal to the flank) over ``protuberance_height`` from its tip,
    # parallel to the flank, with a sharp step to the flank (see
    # GearGeometry.protuberance_corner): it undercuts the gear flank above the fillet
    protuberance: float = 0.0
    protuberance_height: float = 0.0

    def __post_init__(self):
        if self.plane not in ("normal", "transverse"):
            raise GeometryError(f"basic rack plane = {self.plane!r}: expected 'normal' or "
                                "'transverse'")
        if not (self.addendum > 0 and self.dedendum > 0 and self.root_radius >= 0):
            raise GeometryError("basic rack: expected addendum > 0, dedendum > 0, "
                                "root_radius >= 0")
        if self.dedendum <= self.root_radius:
            raise GeometryError(f"basic rack root_radius = {self.root_radius}: expected less "
                                f"than the dedendum {self.dedendum}")
        if not (self.protuberance >= 0 and self.protuberance_height >= 0):
            raise GeometryError("basic rack: expected protuberance >= 0 and "
                                "protuberance_height >= 0")


ISO_RACK = BasicRack()
# ISO 53:1998 (Cylindrical gears for general and heavy engineering - Standard basic rack
# tooth profile), Table 1: basic rack tooth profiles A, B, C and D, alpha_P = 20 deg,
# h_aP = 1.0 m, h_fP = 1.25 m (A, B, C) or 1.40 m (D), rho_fP = 0.38 m (A), 0.30 m (B),
# 0.25 m (C), 0.39 m (D). ISO_RACK (geardyn's default) is profile C.
ISO53_PROFILES: dict[str, BasicRack] = {
    "iso53-a": BasicRack(1.0, 1.25, 0.38),
    "iso53-b": BasicRack(1.0, 1.25, 0.30),
    "iso53-c": BasicRack(1.0, 1.25, 0.25),
    "iso53-d": BasicRack(1.0, 1.40, 0.39),
}


def basic_rack(profile: str | dict | BasicRack | None = None, plane: str = "normal") -> BasicRack:
    """The basic rack of a named ISO 53 profile or of given coefficients.

    Parameters
    ----------
    profile : str, dict, BasicRack or None
        ``"iso53-a"`` .. ``"iso53-d"`` (ISO 53:1998 profiles A-D, any case), a dict of
        coefficients times the module (``addendum``, ``dedendum``, ``root_radius``,
        optional ``protuberance``, ``protuberance_height``; missing ones from profile C),
        a BasicRack, or None for geardyn's default rack (profile C).
    plane : {"normal", "transverse"}
        Which module the coefficients multiply (see :class:`BasicRack`).

    Returns
    -------
    BasicRack

    Raises
    ------
    GeometryError
        For an unknown profile name or coefficients no rack can have.

    Examples
    --------
    >>> r = basic_rack("iso53-d")
    >>> r.addendum, r.dedendum, r.root_radius, r.plane
    (1.0, 1.4, 0.39, 'normal')
    >>> basic_rack({"dedendum": 1.4, "root_radius": 0.39}, plane="transverse").dedendum
    1.4
    >>> basic_rack() == ISO_RACK
    True
    """
    from dataclasses import replace

    if profile is None:
        rack = ISO_RACK
    elif isinstance(profile, BasicRack):
        rack = profile
    elif isinstance(profile, str):
        key = profile.strip().lower()
        if key not in ISO53_PROFILES:
            raise GeometryError(f"basic rack profile {profile!r}: expected one of "
                                f"{', '.join(ISO53_PROFILES)} or a table of coefficients")
        rack = ISO53_PROFILES[key]
    else:
        fields = ("addendum", "dedendum", "root_radius", "protuberance", "protuberance_height")
        unknown = [k for k in profile if k not in fields]
        if unknown:
            raise GeometryError(f"basic rack: unknown coefficient {unknown[0]!r}: expected "
                                f"{', '.join(fields)}")
        c = {k: float(v) for k, v in profile.items()}
        rack = BasicRack(c.get("addendum", 1.0), c.get("dedendum", 1.25),
                         c.get("root_radius", 0.25), plane,
                         c.get("protuberance", 0.0), c.get("protuberance_height", 0.0))
    return rack if rack.plane == plane else replace(rack, plane=plane)


# Drača 2006 / Wang: transverse m_t multiples. Table 2.2 "tip relief 0.5 mm" is this
# rack's root (cutter tip) radius 0.25 m_t, not a profile modification (docs/thesis-notes.md).
THESIS_RACK = BasicRack(plane="transverse")


@dataclass(frozen=True)
class GearGeometry:
    """Geometry of one external cylindrical gear; SI units, beta >= 0 with ``hand``.

    ``rack`` is the generating basic rack; ``tip_diameter`` (m) overrides the tip
    diameter d = 2 (r + h_a + x m_n) the rack gives (e.g. a topped or shortened tip).

    The closed-form sizes (pitch, base, tip and root radii, modules, pitches) are worked
    out on first use and kept on the instance (``functools.cached_property``: the
    geometry is immutable, so they never go stale); a study's variants share the base's
    gears and read them many times.
    """

    teeth: int
    normal_module: float
    normal_pressure_angle: float
    helix_angle: float
    hand: str  # "left", "right" or "spur"
    face_width: float
    profile_shift: float = 0.0
    rack: BasicRack = field(default=ISO_RACK)
    tip_diameter: float | None = None

    @functools.cached_property
    def transverse_module(self) -> float:
        return self.normal_module / math.cos(self.helix_angle)

    @functools.cached_property
    def transverse_pressure_angle(self) -> float:
        return math.atan(math.tan(self.normal_pressure_angle) / math.cos(self.helix_angle))

    @functools.cached_property
    def pitch_radius(self) -> float:
        """Reference radius r = z m_t / 2."""
        return self.teeth * self.transverse_module / 2.0

    @functools.cached_property
    def base_radius(self) -> float:
        """Base radius r_b = r cos(alpha_t)."""
        return self.pitch_radius * math.cos(self.transverse_pressure_angle)

    @functools.cached_property
    def base_helix_angle(self) -> float:
        """sin(beta_b) = sin(beta) cos(alpha_n) (ISO 21771 eq 18)."""
        return math.asin(math.sin(self.helix_angle) * math.cos(self.normal_pressure_angle))

    # -- rack-derived sizes ---------------------------------------------------------
    @functools.cached_property
    def rack_module(self) -> float:
        """The module the rack coefficients multiply: m_n (normal rack) or m_t."""
        return self.normal_module if self.rack.plane == "normal" else self.transverse_module

    @functools.cached_property
    def addendum(self) -> float:
        """Addendum of the gear h_a = h_aP* m (without profile shift), m."""
        return self.rack.addendum * self.rack_module

    @functools.cached_property
    def dedendum(self) -> float:
        """Dedendum h_f = h_fP* m (without profile shift), m."""
        return self.rack.dedendum * self.rack_module

    @functools.cached_property
    def cutter_tip_radius(self) -> float:
        """Tip radius of the generating rack cutter rho_fP* m (= root fillet radius of the
        basic rack), m."""
        return self.rack.root_radius * self.rack_module

    @functools.cached_property
    def profile_shift_length(self) -> float:
        """x m_n (ISO 21771): the rack's datum line moves out by this much, m."""
        return self.profile_shift * self.normal_module

    @functools.cached_property
    def tip_radius(self) -> float:
        """r_a = r + h_aP* m + x m_n (ISO 21771 eq 32 without tip alteration) or the given
        tip diameter / 2."""
        if self.tip_diameter is not None:
            return self.tip_diameter / 2.0
        return self.pitch_radius + self.addendum + self.profile_shift_length

    @functools.cached_property
    def root_radius(self) -> float:
        """r_f = r - h_fP* m + x m_n (ISO 21771 eq 34): the circle the cutter tip sweeps."""
        return self.pitch_radius - self.dedendum + self.profile_shift_length

    @functools.cached_property
    def transverse_base_pitch(self) -> float:
        """p_bt = pi m_t cos(alpha_t) = 2 pi r_b / z (ISO 21771 eq 24)."""
        return math.pi * self.transverse_module * math.cos(self.transverse_pressure_angle)

    @functools.cached_property
    def normal_base_pitch(self) -> float:
        """p_bn = pi m_n cos(alpha_n)."""
        return math.pi * self.normal_module * math.cos(self.normal_pressure_angle)

    def tooth_thickness_transverse(self, radius: float) -> float:
        """Transverse arc tooth thickness at ``radius`` (>= r_b), m:
        s_y = d_y ((pi/2 + 2 x tan alpha_n) / z + inv alpha_t - inv alpha_yt)
        (ISO 21771 eq 63)."""
        if radius < self.base_radius:
            raise GeometryError(f"radius {radius:.6g} m is inside the base circle "
                                f"{self.base_radius:.6g} m")
        ay = math.acos(self.base_radius / radius)
        return 2.0 * radius * (self.half_tooth_angle_at_pitch
                               + involute(self.transverse_pressure_angle) - involute(ay))

    @property
    def half_tooth_angle_at_pitch(self) -> float:
        """Half the angular tooth thickness on the reference circle, rad:
        s_t / (2 r) with s_t = m_t (pi/2 + 2 x tan alpha_n) (ISO 21771 eq 62), i.e.
        (pi/2 + 2 x tan alpha_n) / z."""
        return (math.pi / 2 + 2.0 * self.profile_shift * math.tan(self.normal_pressure_angle)) \
            / self.teeth

    @property
    def tip_thickness_normal(self) -> float:
        """Normal tooth thickness on the tip circle s_an = s_at cos(beta_a), with
        tan(beta_a) = tan(beta) r_a / r (ISO 21771 eqs 65, 19), m; negative when the
        flanks cross below the tip (pointed tooth)."""
        ra = self.tip_radius
        aa = math.acos(min(1.0, self.base_radius / ra))
        s_at = 2.0 * ra * (self.half_tooth_angle_at_pitch + involute(self.transverse_pressure_angle)
                           - involute(aa))
        beta_a = math.atan(math.tan(self.helix_angle) * ra / self.pitch_radius)
        return s_at * math.cos(beta_a)

    @property
    def transverse_cutter_tip_radius(self) -> float:
        """Radius of the circle that stands for the cutter tip rounding in the transverse
        section, m. Transverse rack: rho_fP* m_t. Normal rack: the section of the normal
        tip circle is an ellipse; the circle used is the one that ends the straight flank
        at the same height, rho_n (1 - sin alpha_n) / (1 - sin alpha_t), so that root,
        form radius and undercut limit are exact (the fillet shape is approximate)."""
        if self.rack.plane == "transverse":
            return self.cutter_tip_radius
        return self.cutter_tip_radius * (1.0 - math.sin(self.normal_pressure_angle)) \
            / (1.0 - math.sin(self.transverse_pressure_angle))

    # -- generation limits ----------------------------------------------------------

    @property
    def straight_flank_height(self) -> float:
        """Height below the rack datum line where the cutter's straight flank ends and its
        tip rounding begins: h_fP - rho (1 - sin alpha_P), m (alpha_P of the rack's plane)."""
        ap = (self.normal_pressure_angle if self.rack.plane == "normal"
              else self.transverse_pressure_angle)
        return self.dedendum - self.cutter_tip_radius * (1.0 - math.sin(ap))

    @property
    def min_profile_shift(self) -> float:
        """x_min for no undercut: the straight cutter flank must end above the interference
        point, h_FfP - x m_n <= r sin^2(alpha_t), i.e.
        x_min = (h_FfP - r sin^2 alpha_t) / m_n (DIN 3960 / ISO 21771 sec. 5.4: for the
        ISO rack x_min = h_fP* - rho_fP* (1 - sin alpha_n) - z sin^2 alpha_t / (2 cos beta))."""
        return (self.straight_flank_height
                - self.pitch_radius * math.sin(self.transverse_pressure_angle) ** 2) \
            / self.normal_module

    @property
    def undercut(self) -> bool:
        return self.profile_shift < self.min_profile_shift - 1e-12

    def generated_radius(self, height: float) -> float:
        """Radius of the involute point that a point of the cutter's straight flank at
        ``height`` below the rack datum line generates: roll length r sin alpha_t -
        (height - x m_n) / sin alpha_t from the base circle tangent (ISO 21771 sec. 5.4.3);
        the base radius when that is not positive (undercut)."""
        rb = self.base_radius
        at = self.transverse_pressure_angle
        u = self.pitch_radius * math.sin(at) - (height - self.profile_shift_length) / math.sin(at)
        return rb if u <= 0.0 else math.hypot(rb, u)

    @property
    def form_radius(self) -> float:
        """Radius where the generated involute starts (root form circle, r_Ff): the point
        the end of the cutter's straight flank generates (ISO 21771 sec. 5.4.3). The base
        radius when the gear is undercut. With a protuberance: where the path of the
        protuberance corner meets the involute of the flank (``protuberance_corner``)."""
        if self.rack.protuberance > 0:
            return self.protuberance_corner(2)[2]
        return self.generated_radius(self.straight_flank_height)

    # -- protuberance ---------------------------------------------------------------

    @property
    def protuberance_offset(self) -> float:
        """Normal offset of the protuberance flank in the transverse plane, m: the tool's
        pr m normal to the flank in its own plane; a normal rack's pr m_n divided by
        cos(beta_b) (the flank normal is inclined by beta_b to the transverse plane)."""
        pr = self.rack.protuberance * self.rack_module
        return pr if self.rack.plane == "transverse" else pr / math.cos(self.base_helix_angle)

    @property
    def protuberance_corner_height(self) -> float:
        """Height of the protuberance corner below the rack datum line, h_fP - h_prP, m."""
        return self.dedendum - self.rack.protuberance_height * self.rack_module

    def protuberance_corner(self, n: int = 400) -> tuple[np.ndarray, np.ndarray, float]:
        """(x, y, r_Ff): the flank the protuberance step cuts and the form radius (see
        ``_protuberance_corner``)."""
        x, y, r_ff = _protuberance_corner(self, n)  # cached: the gear is frozen (hashable)
        return x.copy(), y.copy(), r_ff

    def _protuberance_corner(self, n: int) -> tuple[np.ndarray, np.ndarray, float]:
        """(x, y, r_Ff): the flank the protuberance step cuts, in the frame of
        geardyn.gears.profile (flank on the -x side, tooth along +y), ``n`` points from
        the end of the offset involute (radius ``generated_radius(corner height)``) to
        where it meets the involute of the flank, and that radius (the form radius).

        The tool (REXS gives no protuberance angle): the protuberance flank parallel to
        the flank, offset by the protuberance, below the corner height; a step along the
        datum line joins it to the flank. Kinematics of generation (the rack rolls on the
        pitch circle r without slip): a rack point at (a, b) from the rolling point T,
        along the rack line t and the outward normal u, is at
        r u(g) + (a - r psi) t(g) + b u(g), g = g0 + psi, t = du/dg. The outer corner's
        (a, b) follow from the instant it generates the offset involute's end point P_c:
        the common normal there (the involute normal, tangent to the base circle) passes
        through T (the law of gearing); the step's points lie at (a + s, b), 0 <= s <= the
        step's length. The cut flank at a radius is the least polar angle any point of
        the step reaches there (sampled: 81 step points, 4001 rolling angles, crossings
        interpolated); the form radius where that meets the involute, by bisection."""
        if self.undercut:
            raise GeometryError("protuberance on an undercut gear (x below x_min): not "
                                "modelled")
        ap = (self.normal_pressure_angle if self.rack.plane == "normal"
              else self.transverse_pressure_angle)
        h_c = self.protuberance_corner_height
        if not h_c < self.dedendum - self.cutter_tip_radius * (1.0 - math.sin(ap)):
            raise GeometryError(
                f"protuberance_height = {self.rack.protuberance_height:g}: expected more than "
                f"the tip rounding's height rho_fP (1 - sin alpha) = "
                f"{self.rack.root_radius * (1.0 - math.sin(ap)):.4g} (x m)")
        rb, r = self.base_radius, self.pitch_radius
        r_c = self.generated_radius(h_c)
        if r_c <= rb * (1.0 + 1e-9):
            raise GeometryError("protuberance corner below the base circle: not modelled")
        pr = self.protuberance_offset
        at = self.transverse_pressure_angle

        def main_half(rr):
            return self.tooth_thickness_transverse(rr) / (2.0 * rr)
        gc = main_half(r_c) - pr / rb  # the offset involute's half-angle at r_c
        pc = np.array([-r_c * math.sin(gc), r_c * math.cos(gc)])
        tb = gc - math.acos(rb / r_c)  # polar angle of the normal's base tangent point
        B = np.array([-rb * math.sin(tb), rb * math.cos(tb)])
        d = (pc - B) / np.linalg.norm(pc - B)
        T = B + math.sqrt(r * r - rb * rb) * d  # the pitch point on the line of action
        g0 = math.atan2(T[1], T[0])
        u0 = np.array([math.cos(g0), math.sin(g0)])
        t0 = np.array([-math.sin(g0), math.cos(g0)])
        a, b = float((pc - T) @ t0), float((pc - T) @ u0)
        step = pr / math.cos(at)  # the step's length along the datum line
        # t0 points away from the tooth (towards -x here): the step runs from the outer
        # corner (s = 0, on the protuberance flank) to the flank (s = step)
        sv = np.linspace(0.0, step, 81)[:, None]
        psi_max = 4.0 * (self.tip_radius - rb) / r + 4.0 * step / r
        psi = np.linspace(-psi_max, psi_max, 4001)[None, :]
        gg = g0 + psi
        X = r * np.cos(gg) + (a + sv - r * psi) * (-np.sin(gg)) + b * np.cos(gg)
        Y = r * np.sin(gg) + (a + sv - r * psi) * np.cos(gg) + b * np.sin(gg)
        R = np.hypot(X, Y)
        A = np.arctan2(-X, Y)

        def cut(rr: float) -> float:
            dd = R - rr
            c = (dd[:, :-1] * dd[:, 1:] <= 0.0) & (dd[:, :-1] != dd[:, 1:])
            with np.errstate(divide="ignore", invalid="ignore"):
                f = dd[:, :-1] / (dd[:, :-1] - dd[:, 1:])
                ai = A[:, :-1] + f * (A[:, 1:] - A[:, :-1])
            ai = np.where(c & (ai > 0.0), ai, np.inf)
            return float(ai.min())

        def excess(rr: float) -> float:
            return cut(rr) - main_half(rr)

        lo, hi = r_c * (1.0 + 1e-12), r_c + 1e-6
        while excess(hi) < 0.0:
            lo, hi = hi, r_c + 2.0 * (hi - r_c)
            if hi >= self.tip_radius:
                raise GeometryError("protuberance: the step's cut reaches the tip circle")
        r_ff = brentq(excess, lo, hi, xtol=1e-13)
        rr = np.linspace(r_c, r_ff, n)
        ang = np.array([gc] + [min(cut(x), main_half(x)) for x in rr[1:-1]] + [main_half(r_ff)])
        return -rr * np.sin(ang), rr * np.cos(ang), float(r_ff)

    def check(self, name: str = "gear") -> list[str]:
        """Warn (GeometryWarning) for undercut and pointed teeth; return the messages.
        Raises GeometryError for a tip circle inside the root or form circle."""
        msgs = []
        if self.tip_radius <= self.root_radius:
            raise GeometryError(f"{name}: tip diameter {2e3 * self.tip_radius:.6g} mm: expected "
                                f"more than the root diameter {2e3 * self.root_radius:.6g} mm")
        if self.tip_radius <= self.base_radius:
            raise GeometryError(f"{name}: tip diameter {2e3 * self.tip_radius:.6g} mm: expected "
                                f"more than the base diameter {2e3 * self.base_radius:.6g} mm")
        if self.undercut:
            msgs.append(f"{name}: undercut: profile shift x = {self.profile_shift:.4g} is below "
                        f"x_min = {self.min_profile_shift:.4g} for z = {self.teeth}")
        s_an = self.tip_thickness_normal
        if s_an < 0.2 * self.normal_module:
            what = "pointed tooth" if s_an <= 0 else "thin tip"
            msgs.append(f"{name}: {what}: normal tip thickness s_an = {s_an * 1e3:.4g} mm is "
                        f"below 0.2 m_n = {0.2e3 * self.normal_module:.4g} mm")
        for m in msgs:
            warnings.warn(m, GeometryWarning, stacklevel=2)
        return msgs


@dataclass(frozen=True)
class PairGeometry:
    """Operating geometry of an external pair with no backlash (unless a larger centre
    distance is given), with its contact ratios (ISO 21771 sec. 6).

    Lengths on the line of action are measured from T1, where it touches the pinion's
    (gear 1's) base circle: the path of contact runs from ``s_start`` (the wheel's tip
    circle, start of approach when gear 1 drives) to ``s_end`` (gear 1's tip circle);
    the pitch point is at ``s_pitch`` = r_b1 tan(alpha_wt).
    """

    working_pressure_angle: float  # transverse, rad
    centre_distance: float  # m
    working_pitch_radius_1: float
    working_pitch_radius_2: float
    transverse_contact_ratio: float = math.nan  # eps_alpha
    overlap_ratio: float = math.nan  # eps_beta
    path_of_contact: float = math.nan  # g_alpha, m
    transverse_base_pitch: float = math.nan  # p_bt, m
    face_width: float = math.nan  # common face width b, m
    s_start: float = math.nan  # m from T1
    s_end: float = math.nan
    s_pitch: float = math.nan
    line_of_action_length: float = math.nan  # T1 T2 = a_w sin(alpha_wt), m
    mesh_period: float = math.nan  # pinion rotation per mesh cycle, 2 pi / z1, rad
    base_helix_angle: float = 0.0
    backlash_free_centre_distance: float = math.nan
    tip_clearance_1: float = math.nan  # a_w - r_a1 - r_f2, m
    tip_clearance_2: float = math.nan  # a_w - r_a2 - r_f1, m

    @property
    def total_contact_ratio(self) -> float:
        """eps_gamma = eps_alpha + eps_beta."""
        return self.transverse_contact_ratio + self.overlap_ratio

    @property
    def approach_length(self) -> float:
        """g_f: from the start of contact to the pitch point, m."""
        return self.s_pitch - self.s_start

    @property
    def recess_length(self) -> float:
        """g_a: from the pitch point to the end of contact, m."""
        return self.s_end - self.s_pitch


def _check_meshable(g1: GearGeometry, g2: GearGeometry, names: tuple[str, str]) -> None:
    n1, n2 = names
    if not math.isclose(g1.normal_module, g2.normal_module, rel_tol=1e-6):
        raise MeshError(f"{n1}/{n2}: normal module {g1.normal_module * 1e3:.6g} mm ({n1}) and "
                        f"{g2.normal_module * 1e3:.6g} mm ({n2}): expected one normal module "
                        "(m_n = m_t cos(beta) for transverse data)")
    if not math.isclose(g1.normal_pressure_angle, g2.normal_pressure_angle, rel_tol=1e-6):
        raise MeshError(f"{n1}/{n2}: normal pressure angle "
                        f"{math.degrees(g1.normal_pressure_angle):.6g} deg ({n1}) and "
                        f"{math.degrees(g2.normal_pressure_angle):.6g} deg ({n2}): expected one "
                        "normal pressure angle")
    if not math.isclose(g1.helix_angle, g2.helix_angle, rel_tol=1e-6, abs_tol=1e-12):
        raise MeshError(f"{n1}/{n2}: helix angle {math.degrees(g1.helix_angle):.6g} deg ({n1}) "
                        f"and {math.degrees(g2.helix_angle):.6g} deg ({n2}): expected one helix "
                        "angle")
    if g1.helix_angle > 0 and g1.hand == g2.hand:
        raise MeshError(f"{n1}/{n2}: hand: both are {g1.hand}-hand: an external helical pair "
                        "needs opposite hands")


def pair_geometry(g1: GearGeometry, g2: GearGeometry, centre_distance: float | None = None,
                  names: tuple[str, str] = ("gear 1", "gear 2")) -> PairGeometry:
    """Working pressure angle, centre distance and contact ratios of an external pair.

    Backlash-free (ISO 21771 eqs 56, 59):
    inv(alpha_wt) = inv(alpha_t) + 2 tan(alpha_n) (x1 + x2) / (z1 + z2);
    a_w = a cos(alpha_t) / cos(alpha_wt), a = (z1 + z2) m_t / 2.
    With ``centre_distance`` given: cos(alpha_wt) = a cos(alpha_t) / a_w, which must be at
    least the backlash-free distance of the profile shifts (else MeshError).
    Contact ratios (ISO 21771 eqs 95-101):
    g_alpha = sqrt(r_a1^2 - r_b1^2) + sqrt(r_a2^2 - r_b2^2) - a_w sin(alpha_wt),
    eps_alpha = g_alpha / p_bt, eps_beta = b sin(beta) / (pi m_n), b the common face width.
    Raises MeshError for gears that cannot mesh; gives no warnings (see
    :func:`geardyn.gears.pair.check_pair`).
    """
    _check_meshable(g1, g2, names)
    at = g1.transverse_pressure_angle
    x_sum = g1.profile_shift + g2.profile_shift
    z_sum = g1.teeth + g2.teeth
    inv_w = involute(at) + 2.0 * math.tan(g1.normal_pressure_angle) * x_sum / z_sum
    if inv_w <= 0.0:
        raise MeshError(f"{names[0]}/{names[1]}: profile shift sum x1 + x2 = {x_sum:.4g}: too "
                        "negative for a working pressure angle above 0")
    awt = inverse_involute(inv_w) if x_sum != 0.0 else at
    a0 = g1.pitch_radius + g2.pitch_radius
    aw0 = a0 * math.cos(at) / math.cos(awt)
    aw = aw0
    if centre_distance is not None:
        aw = float(centre_distance)
        rb_sum = g1.base_radius + g2.base_radius
        if aw <= rb_sum:
            raise MeshError(f"{names[0]}/{names[1]}: centre distance {aw * 1e3:.6g} mm: expected "
                            f"more than r_b1 + r_b2 = {rb_sum * 1e3:.6g} mm")
        if aw < aw0 * (1.0 - 1e-9):
            x_need = (involute(math.acos(a0 * math.cos(at) / aw)) - involute(at)) * z_sum \
                / (2.0 * math.tan(g1.normal_pressure_angle))
            raise MeshError(f"{names[0]}/{names[1]}: centre distance {aw * 1e3:.6g} mm: the "
                            f"profile shifts x1 + x2 = {x_sum:.4g} need at least "
                            f"{aw0 * 1e3:.6g} mm (that distance needs x1 + x2 <= {x_need:.4g}); "
                            "the teeth would interfere")
        awt = math.acos(a0 * math.cos(at) / aw)
    rb1, rb2 = g1.base_radius, g2.base_radius
    ra1, ra2 = g1.tip_radius, g2.tip_radius
    loa = aw * math.sin(awt)
    s_end = math.sqrt(max(ra1 * ra1 - rb1 * rb1, 0.0))
    s_start = loa - math.sqrt(max(ra2 * ra2 - rb2 * rb2, 0.0))
    p_bt = g1.transverse_base_pitch
    g_alpha = s_end - s_start
    b = min(g1.face_width, g2.face_width)
    eps_b = b * math.sin(g1.helix_angle) / (math.pi * g1.normal_module)
    return PairGeometry(
        awt, aw, rb1 / math.cos(awt), rb2 / math.cos(awt),
        transverse_contact_ratio=g_alpha / p_bt,
        overlap_ratio=eps_b,
        path_of_contact=g_alpha,
        transverse_base_pitch=p_bt,
        face_width=b,
        s_start=s_start,
        s_end=s_end,
        s_pitch=rb1 * math.tan(awt),
        line_of_action_length=loa,
        mesh_period=2.0 * math.pi / g1.teeth,
        base_helix_angle=g1.base_helix_angle,
        backlash_free_centre_distance=aw0,
        tip_clearance_1=aw - ra1 - g2.root_radius,
        tip_clearance_2=aw - ra2 - g1.root_radius,
    )


@functools.lru_cache(maxsize=128)
def _protuberance_corner(gear: GearGeometry, n: int) -> tuple[np.ndarray, np.ndarray, float]:
    return gear._protuberance_corner(n)
