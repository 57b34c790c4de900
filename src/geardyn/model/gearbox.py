"""The gearbox as validated plain data: shafts, gears, meshes, bearings, operation.

No matrices here. Every quantity is SI (m, kg, N, rad). Objects are frozen; a variant
is a new Gearbox made with ``dataclasses.replace``.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ..gears.geometry import GearGeometry
from ..gears.profile import FlankModifications

if TYPE_CHECKING:
    from .layout import ShaftState


class ModelError(ValueError):
    """An invalid gearbox: ``field`` is the deck path, ``value`` what was given,
    ``expected`` what is expected."""

    def __init__(self, field: str, value: object, expected: str):
        self.field = field
        self.value = value
        self.expected = expected
        super().__init__(f"{field} = {value!r}: {expected}")


@dataclass(frozen=True)
class Material:
    name: str
    E: float  # Young's modulus, Pa
    nu: float  # Poisson's ratio
    density: float  # kg/m^3
    G: float  # shear modulus, Pa (E / 2(1+nu) unless given)


@dataclass(frozen=True)
class Section:
    """A uniform length of shaft: length, outer and inner diameter (m), element count."""

    length: float
    outer_diameter: float
    inner_diameter: float
    elements: int


@dataclass(frozen=True)
class Shaft:
    name: str
    material: str
    sections: tuple[Section, ...]
    position: tuple[float, float] | None = None  # (x, y) of the axis, m; None: from layout
    z0: float = 0.0  # global axial coordinate of the shaft's start, m

    @property
    def length(self) -> float:
        return sum(s.length for s in self.sections)


@dataclass(frozen=True)
class Gear:
    """A rigid gear body on a shaft at axial ``position`` (m from the shaft start).

    ``node`` (1-based, counted on the shaft's section mesh) may be given instead of a
    position; it is resolved when the FE model is built.
    """

    name: str
    shaft: str
    position: float | None
    node: int | None
    geometry: GearGeometry
    bore_radius: float
    material: str
    mods: FlankModifications | None = None  # for the LTCA
    # given rigid-body data (a webbed or spoked gear, from a drawing) instead of the solid
    # annulus from pitch radius to bore: kg, kg m^2 about the gear's axis and a diameter
    inertia: tuple[float, float, float] | None = None  # (mass, polar, diametral)
    # teeth cut into the shaft (an integral pinion): the shaft's beam carries the body and
    # the gear's rigid body is the toothed rim only, the annulus from root to pitch radius
    integral: bool = False


@dataclass(frozen=True)
class SteHarmonic:
    """One harmonic of a static transmission error e(t) = amplitude sin(order w t + phase
    + order Pi) (thesis eq 3.4.3): amplitude in m, phase (Gamma_r) in rad."""

    order: int
    amplitude: float
    phase: float = 0.0


@dataclass(frozen=True)
class LtcaRequest:
    """Which mesh values come from the loaded tooth contact analysis (geardyn.contact)."""

    stiffness: bool = True
    ste: bool = True
    teeth_only: bool = False  # use the teeth-only stiffness (default hub-to-hub)
    orders: int = 3  # STE harmonics handed over
    slices: int = 15
    positions: int = 24
    face_coupling: bool = False  # slices coupled along the face (geardyn.contact.face)
    # "none" (aligned), "system" (the static solution's, iterated with the mesh's tilt
    # stiffness: geardyn.static.loop) or a given transverse mismatch across the face (m)
    misalignment: str | float = "none"
    body_axial: bool = False  # the bodies' axial compliance (geardyn.contact.body)
    body_spread: bool | str = False  # the blank spread along the face: True, "3d" or no

    @property
    def wanted(self) -> bool:
        """Whether the model takes any mesh value from the LTCA (else the request only
        carries the options of analyses that run it, e.g. `geardyn static --ltca`)."""
        return self.stiffness or self.ste


@dataclass(frozen=True)
class Mesh:
    """A gear mesh: ``gears[0]`` drives ``gears[1]`` (power flows from the input).

    alpha: centre-line angle from gear 1 to gear 2, from +x (rad).
    stiffness: mean mesh stiffness along the line of action, N/m.
    torque_direction: "ccw" or "cw" torque on the driving gear, or None to derive it
    from the input torque through the train.
    """

    name: str
    gears: tuple[str, str]
    stiffness: float
    alpha: float
    torque_direction: str | None = None
    ste: tuple[SteHarmonic, ...] = ()
    phase: float | None = None  # Pi relative to the first mesh, rad; None: thesis eq 3.4.4
    gamma: float = 0.0  # angle between reference teeth of the two gears on the driver's shaft
    ltca: LtcaRequest | None = None  # stiffness and/or STE to compute from the geometry
    damping: float = 0.0  # viscous mesh damping along the line of action, N s/m
    # the stiffness spread along the face (ltca.misalignment = "system"): (centre, second
    # moment) of its distribution about mid-face along +z (m, m^2); None: one spring
    face: tuple[float, float] | None = None
    # the transverse mismatch (m) the LTCA values were computed with
    ltca_misalignment: float = 0.0
    ltca_iterations: int = 0  # static solves the misalignment loop took (0: no loop)
    backlash: float | None = None  # m; None: the back flank never closes (nonlinear model)
    # k(theta) / k - 1 = sum a cos(r theta + phi): ((r, a, phi), ...), or "ltca"
    stiffness_variation: tuple[tuple[int, float, float], ...] | str = ()


@dataclass(frozen=True)
class Bearing:
    """Linear bearing of shaft ``shaft`` (at ``position`` or ``node``) to the rigid housing,
    or, when ``outer`` names a shaft, to that shaft at ``outer_position`` or
    ``outer_node`` (a needle bearing of one shaft inside another, an idler on a pin).
    Diagonal stiffness (kx, ky, kz in N/m; k_theta_x, k_theta_y, k_theta_z in N m/rad)
    times ``scale``; diagonal viscous damping (N s/m, N m s/rad) or None."""

    name: str
    shaft: str
    position: float | None
    node: int | None
    stiffness: tuple[float, float, float, float, float, float]
    scale: float = 1.0
    damping: tuple[float, float, float, float, float, float] | None = None
    outer: str | None = None
    outer_position: float | None = None
    outer_node: int | None = None


@dataclass(frozen=True)
class Disk:
    """A rigid body (motor rotor, brake disc, flywheel, load inertia) on node ``node`` or
    at axial ``position`` of shaft ``shaft``: mass (kg), polar and diametral inertia about
    its centre of mass (kg m^2), centre of mass ``offset`` m along +z from the node.
    ``shaft`` None: a body on a node of its own at the end of the couplings whose ``to``
    names it."""

    name: str
    shaft: str | None
    position: float | None
    node: int | None
    mass: float
    polar_inertia: float
    diametral_inertia: float
    offset: float = 0.0


@dataclass(frozen=True)
class Point:
    """A named point on shaft ``shaft`` at axial ``position`` (m) or node ``node``: a node
    is placed there and its DOFs are named 'NAME:COMPONENT' (loads, reported DOFs)."""

    name: str
    shaft: str
    position: float | None
    node: int | None


@dataclass(frozen=True)
class Coupling:
    """A shaft coupling between shaft ``shaft`` (at ``position`` or ``node``) and shaft
    ``to`` (at ``to_position`` or ``to_node``), or the housing when ``to`` is None (a
    torsional restraint: a brake, a grounded torsion spring). ``stiffness`` and
    ``damping``: diagonal over x, y, z, theta_x, theta_y, theta_z (radial, radial, axial,
    bending, bending, torsional; N/m, N m/rad; N s/m, N m s/rad)."""

    name: str
    shaft: str
    position: float | None
    node: int | None
    stiffness: tuple[float, float, float, float, float, float]
    damping: tuple[float, float, float, float, float, float] | None = None
    to: str | None = None
    to_position: float | None = None
    to_node: int | None = None


@dataclass(frozen=True)
class Operation:
    input_shaft: str
    torque: float  # N m, magnitude
    direction: str  # "ccw" or "cw", about +z
    output_shaft: str | None = None  # the driven end of the line (informative, checked)


@dataclass(frozen=True)
class ModelOptions:
    convention: str = "consistent"  # see geardyn.conventions
    mass: str = "lumped"  # "lumped" (thesis eq 3.2.4) or "consistent"
    shear_constant: float | str = "cowper"  # A/A_s, or "cowper" per section


@dataclass(frozen=True)
class Response:
    """Forced-response settings: input shaft speeds (rad/s), damping, solver, outputs.

    damping: one modal ratio or one per mode (ignored when ``rayleigh`` is given);
    rayleigh: (a, b) with C = a M + b K; modes: number of modes in the modal summation
    (None: all); combine: "peak" (time-domain peak of the summed signal), "orders" (the
    largest single order) or "draca2006" (complex sum of eq 3.7.19); dofs: named DOFs
    whose response is reported; model: "linear" (mean stiffness, the frequency-domain
    solvers), "parametric" (mesh-stiffness variation) or "nonlinear" (variation and tooth
    separation with backlash), both by harmonic balance on a reduced model.
    """

    speeds: tuple[float, ...]
    damping: tuple[float, ...] = (0.035,)
    rayleigh: tuple[float, float] | None = None
    modes: int | None = None
    combine: str = "peak"
    solver: str = "modal"
    dofs: tuple[str, ...] = ()
    model: str = "linear"  # "linear" | "parametric" | "nonlinear" (geardyn.nonlinear)
    harmonics: int | None = None  # harmonic-balance harmonics of the base frequency
    reduced_modes: int | None = None  # modes of the reduced model (None: see run_nonlinear)

    @functools.cached_property
    def speed_array(self) -> np.ndarray:
        """``speeds`` as a read-only float array (rad/s), made on first use and kept (the
        Response is immutable; a study's variants share their base's)."""
        a = np.array(self.speeds, dtype=float)
        a.flags.writeable = False
        return a


@dataclass(frozen=True)
class Gearbox:
    name: str
    materials: dict[str, Material]
    shafts: dict[str, Shaft]
    gears: dict[str, Gear]
    meshes: dict[str, Mesh]
    bearings: dict[str, Bearing]
    operation: Operation
    options: ModelOptions = field(default_factory=ModelOptions)
    response: Response | None = None
    disks: dict[str, Disk] = field(default_factory=dict)
    couplings: dict[str, Coupling] = field(default_factory=dict)
    # external static loads on named DOFs (N, N m): the deck's [loads] table
    loads: dict[str, float] = field(default_factory=dict)
    points: dict[str, Point] = field(default_factory=dict)

    def gears_on(self, shaft: str) -> list[Gear]:
        return [g for g in self.gears.values() if g.shaft == shaft]

    @functools.cached_property
    def shaft_states(self) -> Mapping[str, ShaftState]:
        """Speed ratio, direction and torque of every shaft reached from the input shaft
        (``geardyn.model.layout.train``), typed read-only; worked out on first use and
        kept on the instance (the Gearbox is immutable: ``dataclasses.replace`` makes a
        new one; a plain dict, so the Gearbox still pickles). Raises ModelError as
        ``train`` does (nothing kept)."""
        from .layout import walk_train

        return walk_train(self)
