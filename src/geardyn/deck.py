"""TOML gearbox deck: schema (pydantic), units (pint), overrides, and the Gearbox it makes.

A deck is read as a plain dict, ``--set PATH=VALUE`` overrides are applied to that dict
(the same dotted paths studies use: ``bearings.*.scale``, ``shafts.input.sections.0.length``,
``meshes.m34.alpha``), the dict is validated against the schema below, and the result is
turned into a validated ``geardyn.model.Gearbox``. Every failure is a DeckError with one
message naming the field, the value and what is expected.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import re
import tomllib
import typing
from collections.abc import Collection, Iterable, Mapping
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    ValidationError,
    field_validator,
    model_validator,
)

from .gears.geometry import (
    ISO_RACK,
    THESIS_RACK,
    GearGeometry,
    GeometryError,
    basic_rack,
    normal_from_transverse,
)
from .model import gearbox as gm
from .model.validate import validate
from .units import shorten, show, to_si


class DeckError(ValueError):
    """An invalid deck; the message names the field, the value and what is expected."""


def _q(unit: str):
    def conv(v: Any) -> float:
        return to_si(v, unit)

    return BeforeValidator(conv)


def _angle(v: Any) -> float:
    a = to_si(v, "rad")
    if not isinstance(v, str) and abs(a) > 2 * math.pi:
        raise ValueError(
            f"expected an angle; plain numbers are radians and {v!r} rad is more than a "
            f"turn: write it with units, e.g. '{v} deg'"
        )
    return a


def _no_bool(v: Any) -> Any:
    if isinstance(v, bool):
        raise ValueError("expected a number, not a boolean")
    if isinstance(v, str):  # a plain quantity is a number: "0.035" is not read as 0.035
        raise ValueError("expected a plain number (no quotes), not a string")
    if isinstance(v, int) and abs(v) > 10**300:
        raise ValueError("expected a finite number")
    return v


def _shear(v: Any) -> Any:
    if v == "cowper" or (isinstance(v, int | float) and not isinstance(v, bool)
                         and 0 < v < math.inf):
        return v
    raise ValueError("expected 'cowper' or a positive number A/A_s (10/9 for a solid circle)")


NoBool = BeforeValidator(_no_bool)
Count = Annotated[int, NoBool]
Number = Annotated[float, NoBool]
Length = Annotated[float, _q("m")]
PosLength = Annotated[float, _q("m"), Field(gt=0)]
NonNegLength = Annotated[float, _q("m"), Field(ge=0)]
Angle = Annotated[float, BeforeValidator(_angle)]
Stiffness = Annotated[float, _q("N/m"), Field(ge=0)]
RotStiffness = Annotated[float, _q("N*m/rad"), Field(ge=0)]
Damping = Annotated[float, _q("N*s/m"), Field(ge=0)]
RotDamping = Annotated[float, _q("N*m*s/rad"), Field(ge=0)]
Pressure = Annotated[float, _q("Pa"), Field(gt=0)]
Density = Annotated[float, _q("kg/m^3"), Field(gt=0)]
Torque = Annotated[float, _q("N*m"), Field(ge=0)]
Mass = Annotated[float, _q("kg"), Field(gt=0)]
Inertia = Annotated[float, _q("kg*m^2"), Field(ge=0)]
Direction = Literal["ccw", "cw"]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class MaterialDeck(_Strict):
    youngs_modulus: Pressure
    poisson_ratio: Annotated[Number, Field(gt=-1.0, lt=0.5)]
    density: Density
    shear_modulus: Pressure | None = None


class SectionDeck(_Strict):
    length: PosLength
    outer_diameter: PosLength
    inner_diameter: NonNegLength = 0.0
    elements: Annotated[Count, Field(ge=1, le=100000)]

    @model_validator(mode="after")
    def _bore(self):
        if self.inner_diameter >= self.outer_diameter:
            raise ValueError(
                f"inner_diameter = {self.inner_diameter:.6g} m: expected less than "
                f"outer_diameter ({self.outer_diameter:.6g} m)"
            )
        return self


class ShaftDeck(_Strict):
    material: str
    sections: list[SectionDeck] = Field(min_length=1)
    position: tuple[Length, Length] | None = None
    z0: Length = 0.0


class _Placed(_Strict):
    position: NonNegLength | None = None
    node: Annotated[Count, Field(ge=1)] | None = None

    @model_validator(mode="after")
    def _one_place(self):
        if (self.position is None) == (self.node is None):
            got = "neither" if self.position is None else "both"
            raise ValueError("expected exactly one of 'position' (axial, from the shaft start) "
                             f"or 'node' (1-based node number on the shaft), got {got}")
        return self


class PointDeck(_Placed):
    """A named point on a shaft (a node is placed there): its DOFs are 'NAME:COMPONENT',
    like a gear's, for [loads] and response.dofs (a load application point, a sensor)."""

    shaft: str


class RackProfileDeck(_Strict):
    """A basic rack of its own: coefficients times the module (ISO 53 sec. 4); the
    defaults are ISO 53 profile C (geardyn's default rack)."""

    addendum: Annotated[Number, Field(gt=0.0, le=3.0)] = 1.0
    dedendum: Annotated[Number, Field(gt=0.0, le=3.0)] = 1.25
    root_radius: Annotated[Number, Field(ge=0.0, le=2.0)] = 0.25
    protuberance: Annotated[Number, Field(ge=0.0, le=1.0)] = 0.0
    protuberance_height: Annotated[Number, Field(ge=0.0, le=3.0)] = 0.0

    @model_validator(mode="after")
    def _fillet(self):
        if self.root_radius >= self.dedendum:
            raise ValueError(f"root_radius = {self.root_radius:.6g}: expected less than the "
                             f"dedendum ({self.dedendum:.6g})")
        return self


def _rack_name(v: Any) -> Any:
    """An ISO 53 profile name -> its coefficients (a table passes through)."""
    from .gears.geometry import ISO53_PROFILES

    if isinstance(v, str):
        rack = ISO53_PROFILES.get(v.strip().lower())
        if rack is None:
            raise ValueError(f"expected one of {', '.join(map(repr, ISO53_PROFILES))} (ISO 53 "
                             "profiles A-D) or a table of coefficients, e.g. { addendum = 1.0, "
                             "dedendum = 1.4, root_radius = 0.39 }")
        return {"addendum": rack.addendum, "dedendum": rack.dedendum,
                "root_radius": rack.root_radius}
    return v


RackProfile = Annotated[RackProfileDeck, BeforeValidator(_rack_name)]


class GearDeck(_Placed):
    shaft: str
    teeth: Annotated[Count, Field(ge=5, le=10000)]
    module: PosLength
    module_type: Literal["normal", "transverse"] = "normal"
    pressure_angle: Angle = math.radians(20.0)
    helix_angle: Angle = 0.0
    hand: Literal["left", "right", "spur"] = "spur"
    face_width: PosLength
    bore_radius: NonNegLength | None = None  # required unless integral
    integral: bool = False  # teeth cut into the shaft: rigid body = rim, root to pitch
    profile_shift: Annotated[Number, Field(ge=-3.0, le=3.0)] = 0.0
    material: str | None = None
    rack: Literal["normal", "transverse"] = "normal"
    # basic rack profile: ISO 53 profile A-D by name or coefficients of its own (times
    # the module of ``rack``'s plane); None: geardyn's default rack (ISO 53 profile C, or
    # the thesis' transverse rack with rack = "transverse")
    rack_profile: RackProfile | None = None
    # flank modifications (ISO 21771 sec. 8), used by the LTCA: amounts along the flank
    # normal, lengths along the roll length from the tip (tip relief) or the form circle
    tip_relief: NonNegLength = 0.0
    tip_relief_length: NonNegLength = 0.0
    tip_relief_shape: Literal["linear", "parabolic"] = "linear"
    root_relief: NonNegLength = 0.0
    root_relief_length: NonNegLength = 0.0
    root_relief_shape: Literal["linear", "parabolic"] = "linear"
    crowning: NonNegLength = 0.0  # lead crowning C_beta, at each face end
    # lead modifications (ISO 21771 sec. 8, ISO 1328-1 helix deviations), used by the LTCA
    # as amounts of its gap along the line of action in the transverse plane, along the
    # face from the end on the gearbox's -z side ("start") to the +z side ("end"):
    # helix slope deviation f_Hbeta (signed: positive removes material towards the end),
    # end relief amount and length at each end
    helix_slope_deviation: Length = 0.0
    end_relief_start: NonNegLength = 0.0
    end_relief_start_length: NonNegLength = 0.0
    end_relief_end: NonNegLength = 0.0
    end_relief_end_length: NonNegLength = 0.0
    end_relief_shape: Literal["linear", "parabolic"] = "linear"
    # given rigid-body data instead of the solid annulus from pitch radius to bore
    mass: Mass | None = None
    polar_inertia: Inertia | None = None
    diametral_inertia: Inertia | None = None

    @model_validator(mode="after")
    def _inertia_all_or_none(self):
        given = [k for k in _INERTIA_KEYS if getattr(self, k) is not None]
        if given and len(given) < 3:
            missing = [k for k in _INERTIA_KEYS if k not in given]
            raise ValueError(f"{missing[0]}: missing; expected all of mass, polar_inertia and "
                             f"diametral_inertia (a gear's own rigid-body data) or none "
                             "(the solid annulus from pitch radius to bore)")
        return self

    @model_validator(mode="after")
    def _bore_or_integral(self):
        if self.bore_radius is None and not self.integral:
            raise ValueError("bore_radius: missing; expected the gear's bore radius, or "
                             "integral = true (teeth cut into the shaft)")
        return self

    @model_validator(mode="after")
    def _relief_lengths(self):
        pairs = [(f"{k}_relief", f"{k}_relief_length") for k in ("tip", "root")]
        pairs += [(f"end_relief_{k}", f"end_relief_{k}_length") for k in ("start", "end")]
        for relief, length in pairs:
            if getattr(self, relief) > 0 and getattr(self, length) <= 0:
                raise ValueError(f"{length}: expected a length > 0 with {relief}")
            if relief.startswith("end_") and getattr(self, relief) > 0 and \
                    getattr(self, length) > self.face_width:
                raise ValueError(f"{length} = {getattr(self, length):.6g} m: expected at most "
                                 f"the face width ({self.face_width:.6g} m)")
        return self

    def modifications(self, geo: GearGeometry):
        """The FlankModifications of this gear, or None if it has none."""
        from .gears.profile import FlankModifications

        keys = ("tip_relief", "tip_relief_length", "tip_relief_shape", "root_relief",
                "root_relief_length", "root_relief_shape", "crowning", "end_relief_start",
                "end_relief_start_length", "end_relief_end", "end_relief_end_length",
                "end_relief_shape")
        if not (self.tip_relief or self.root_relief or self.crowning or self.end_relief_start
                or self.end_relief_end or self.helix_slope_deviation):
            return None
        return FlankModifications.for_gear(geo, helix_slope=self.helix_slope_deviation,
                                           **{k: getattr(self, k) for k in keys})

    @model_validator(mode="after")
    def _angles(self):
        if not (0.0 < self.pressure_angle < math.radians(45.0)):
            raise ValueError(f"pressure_angle = {math.degrees(self.pressure_angle):.6g} deg: "
                             "expected between 0 and 45 deg")
        if not (0.0 <= self.helix_angle < math.radians(60.0)):
            raise ValueError(f"helix_angle = {math.degrees(self.helix_angle):.6g} deg: expected "
                             "0 to 60 deg (give the hand with 'hand')")
        if self.helix_angle > 0 and self.hand == "spur":
            raise ValueError(f"hand = 'spur': expected 'left' or 'right' on a helical gear "
                             f"(helix_angle {math.degrees(self.helix_angle):.6g} deg)")
        if self.helix_angle == 0 and self.hand != "spur":
            raise ValueError(f"hand = {self.hand!r}: expected 'spur' on a spur gear "
                             "(helix_angle 0)")
        return self


_INERTIA_KEYS = ("mass", "polar_inertia", "diametral_inertia")


class DiskDeck(_Placed):
    """A rigid body on a shaft node: given ``mass``, ``polar_inertia``,
    ``diametral_inertia`` (about its centre of mass), or an annulus of ``outer_diameter``,
    ``inner_diameter``, ``width`` and ``material``; ``offset`` of its centre of mass along
    +z from the node. Without ``shaft`` (and without ``position``/``node``) the disk is a
    body of its own, on a node at the end of a coupling whose ``to`` names it (a motor or
    load inertia)."""

    shaft: str | None = None

    @model_validator(mode="after")
    def _one_place(self):
        if self.shaft is None:
            if self.position is not None or self.node is not None:
                raise ValueError("shaft: missing; 'position'/'node' place a disk on a shaft "
                                 "(leave both out for a disk at a coupling's end)")
            return self
        return _Placed._one_place(self)
    mass: Mass | None = None
    polar_inertia: Inertia | None = None
    diametral_inertia: Inertia | None = None
    outer_diameter: PosLength | None = None
    inner_diameter: NonNegLength = 0.0
    width: PosLength | None = None
    material: str | None = None
    offset: Length = 0.0

    @model_validator(mode="after")
    def _data_or_geometry(self):
        given = [k for k in _INERTIA_KEYS if getattr(self, k) is not None]
        geo = [k for k in ("outer_diameter", "width", "material") if getattr(self, k) is not None]
        if given and geo:
            raise ValueError(f"{geo[0]}: expected either mass, polar_inertia and "
                             "diametral_inertia or the geometry (outer_diameter, "
                             "inner_diameter, width, material), not both")
        if given and len(given) < 3:
            missing = [k for k in _INERTIA_KEYS if k not in given][0]
            raise ValueError(f"{missing}: missing; expected all of mass, polar_inertia and "
                             "diametral_inertia (or the geometry instead)")
        if not given and len(geo) < 3:
            missing = [k for k in ("outer_diameter", "width", "material") if k not in geo][0]
            raise ValueError(f"{missing}: missing; expected mass, polar_inertia and "
                             "diametral_inertia, or outer_diameter, width and material "
                             "(and optional inner_diameter)")
        if geo and self.inner_diameter >= self.outer_diameter:
            raise ValueError(f"inner_diameter = {self.inner_diameter:.6g} m: expected less "
                             f"than outer_diameter ({self.outer_diameter:.6g} m)")
        return self


class CouplingDeck(_Placed):
    """A shaft coupling from ``shaft`` (at ``position`` or ``node``) to shaft ``to`` (at
    ``to_position`` or ``to_node``) or to disk ``to``, or to the housing when ``to`` is
    left out; diagonal stiffness and damping."""

    shaft: str
    to: str | None = None
    to_position: NonNegLength | None = None
    to_node: Annotated[Count, Field(ge=1)] | None = None
    torsional_stiffness: RotStiffness
    radial_stiffness: Stiffness = 0.0
    axial_stiffness: Stiffness = 0.0
    bending_stiffness: RotStiffness = 0.0
    torsional_damping: RotDamping = 0.0
    radial_damping: Damping = 0.0
    axial_damping: Damping = 0.0
    bending_damping: RotDamping = 0.0

    @model_validator(mode="after")
    def _to_place(self):
        given = (self.to_position is not None) + (self.to_node is not None)
        if self.to is None and given:
            raise ValueError("to: missing; 'to_position'/'to_node' need 'to' (the shaft at "
                             "the coupling's other end)")
        if given > 1:
            raise ValueError("to_node: expected exactly one of 'to_position' (axial, from "
                             "the other shaft's start) or 'to_node'")
        return self

    def matrices(self):
        """(stiffness, damping) six-tuples over x, y, z, theta_x, theta_y, theta_z."""
        k = (self.radial_stiffness, self.radial_stiffness, self.axial_stiffness,
             self.bending_stiffness, self.bending_stiffness, self.torsional_stiffness)
        c = (self.radial_damping, self.radial_damping, self.axial_damping,
             self.bending_damping, self.bending_damping, self.torsional_damping)
        return k, c


class SteDeck(_Strict):
    """One STE harmonic: e_r sin(r w_m t + phase + r Pi) (thesis eq 3.4.3)."""

    order: Annotated[Count, Field(ge=1, le=1000)]
    amplitude: Annotated[float, _q("m"), Field(ge=0)]
    phase: Angle = 0.0


def _stiffness_or_ltca(v: Any) -> float | str:
    if isinstance(v, str) and v.strip() == "ltca":
        return "ltca"
    try:
        k = to_si(v, "N/m")
    except ValueError as exc:
        raise ValueError(f"{exc}; or 'ltca' to compute it from the gear geometry") from None
    if not k > 0:
        raise ValueError("expected a stiffness greater than 0 N/m, or 'ltca' to compute it "
                         "from the gear geometry")
    return k


def _misalignment_value(v: Any) -> float | str | None:
    if v is None or (isinstance(v, str) and v.strip() in ("system", "none")):
        return v.strip() if isinstance(v, str) else v
    try:
        return to_si(v, "m")
    except ValueError as exc:
        raise ValueError(f"{exc}; or 'system' (the static solution's misalignment) or "
                         "'none' (aligned)") from None


class LtcaDeck(_Strict):
    """Options of the loaded tooth contact analysis behind ``stiffness = "ltca"`` and
    ``ste = "ltca"``."""

    teeth_only: bool = False
    orders: Annotated[Count, Field(ge=1, le=12)] = 3
    slices: Annotated[Count, Field(ge=1, le=200)] = 15
    positions: Annotated[Count, Field(ge=4, le=720)] = 24
    # couple the slices along the face (tooth-plate influence, geardyn.contact.face);
    # false: the thin-slice model of uncoupled slices
    face_coupling: bool = False
    # add the gear bodies' axial (out-of-plane) compliance under a helical mesh's axial
    # force (3D FE of the blank held at its bore, geardyn.contact.body)
    body_axial: bool = False
    # spread the blank's compliance along the face instead of slice by slice: true, each
    # body's rotation at its root circle by the blank's torsion (geardyn.contact.face);
    # "3d", the blank's whole share with its 3D response along the face (contact.body)
    body_spread: bool | Literal["3d"] = False
    # the misalignment in the LTCA's gap: "system" (the static solution's, iterated with
    # the mesh's tilt stiffness until it settles; the default with stiffness = "ltca"),
    # "none" (aligned; the default otherwise) or a given transverse mismatch across the
    # face (signed: positive closes the +z end)
    misalignment: Annotated[float | str | None, BeforeValidator(_misalignment_value)] = None


class StiffnessHarmonicDeck(_Strict):
    """One harmonic of the mesh-stiffness variation over the mesh cycle, a fraction of the
    mean: k(theta) = k (1 + sum amplitude cos(order theta + phase))."""

    order: Annotated[Count, Field(ge=1, le=50)]
    amplitude: Annotated[Number, Field(gt=-1.0, lt=1.0)]
    phase: Angle = 0.0


class MeshDeck(_Strict):
    gears: tuple[str, str]
    stiffness: Annotated[float | str, BeforeValidator(_stiffness_or_ltca)]
    alpha: Angle
    torque_direction: Direction | None = None
    ste: Literal["ltca"] | list[SteDeck] = []
    ltca: LtcaDeck = LtcaDeck()
    phase: Literal["auto"] | Angle = "auto"
    gamma: Angle = 0.0
    damping: Damping = 0.0
    backlash: PosLength | None = None  # response.model = "nonlinear": back flank closes
    stiffness_variation: Literal["ltca"] | list[StiffnessHarmonicDeck] = []


Speed = Annotated[float, _q("rad/s")]


class SpeedRangeDeck(_Strict):
    start: Speed
    stop: Speed
    count: Annotated[Count, Field(ge=1, le=1_000_000)] = 500

    @model_validator(mode="after")
    def _range(self):
        if self.start <= 0:
            raise ValueError(f"start = {self.start:.6g} rad/s: expected a positive input speed")
        if self.stop < self.start or (self.stop == self.start and self.count > 1):
            raise ValueError(f"stop = {self.stop:.6g} rad/s: expected more than start "
                             f"({self.start:.6g} rad/s)")
        if self.count == 1 and self.stop != self.start:
            raise ValueError(f"count = 1: expected at least 2 speeds from start "
                             f"({self.start:.6g} rad/s) to stop ({self.stop:.6g} rad/s), or "
                             "stop equal to start for one speed")
        return self


DampingRatio = Annotated[Number, Field(gt=0.0, lt=1.0)]


class RayleighDeck(_Strict):
    alpha: Annotated[Number, Field(ge=0.0)]  # 1/s, times M
    beta: Annotated[Number, Field(ge=0.0)]  # s, times K

    @model_validator(mode="after")
    def _some(self):
        if self.alpha == 0 and self.beta == 0:
            raise ValueError("expected alpha > 0 or beta > 0 (zero damping has unbounded "
                             "resonances)")
        return self


class ResponseDeck(_Strict):
    speed: SpeedRangeDeck
    damping: DampingRatio | list[DampingRatio] = 0.035
    rayleigh: RayleighDeck | None = None
    modes: Annotated[Count, Field(ge=1)] | None = None
    combine: Literal["peak", "orders", "draca2006"] = "peak"
    solver: Literal["modal", "direct"] = "modal"
    dofs: list[str] = []
    model: Literal["linear", "parametric", "nonlinear"] = "linear"
    harmonics: Annotated[Count, Field(ge=1, le=200)] | None = None  # harmonic balance
    reduced_modes: Annotated[Count, Field(ge=1)] | None = None  # reduced model's modes


class BearingDeck(_Placed):
    shaft: str
    kx: Stiffness
    ky: Stiffness
    kz: Stiffness
    k_theta_x: RotStiffness = 0.0
    k_theta_y: RotStiffness = 0.0
    k_theta_z: RotStiffness = 0.0
    scale: Annotated[Number, Field(gt=0)] = 1.0
    cx: Damping = 0.0
    cy: Damping = 0.0
    cz: Damping = 0.0
    c_theta_x: RotDamping = 0.0
    c_theta_y: RotDamping = 0.0
    c_theta_z: RotDamping = 0.0
    outer: str | None = None  # the outer shaft of a bearing between two shafts
    outer_position: NonNegLength | None = None
    outer_node: Annotated[Count, Field(ge=1)] | None = None

    @model_validator(mode="after")
    def _outer_place(self):
        given = (self.outer_position is not None) + (self.outer_node is not None)
        if self.outer is None and given:
            raise ValueError("'outer_position'/'outer_node' need 'outer' (the outer shaft)")
        if self.outer is not None and given != 1:
            raise ValueError("expected exactly one of 'outer_position' (axial, from the outer "
                             "shaft's start) or 'outer_node' for a bearing between shafts")
        return self


class OperationDeck(_Strict):
    input_shaft: str  # the driving end of the line (a motor shaft, or the gearbox input)
    torque: Torque
    direction: Direction = "ccw"
    output_shaft: str | None = None  # the driven end (checked to be driven from the input)


class ModelDeck(_Strict):
    convention: Literal["consistent", "draca2006"] = "consistent"
    mass: Literal["lumped", "consistent"] = "lumped"
    shear_constant: Annotated[Literal["cowper"] | float, BeforeValidator(_shear)] = "cowper"


class Deck(_Strict):
    name: str = "gearbox"
    model: ModelDeck = ModelDeck()
    materials: dict[str, MaterialDeck] = Field(min_length=1)
    shafts: dict[str, ShaftDeck] = Field(min_length=1)
    gears: dict[str, GearDeck] = {}
    meshes: dict[str, MeshDeck] = {}
    bearings: dict[str, BearingDeck] = {}
    disks: dict[str, DiskDeck] = {}
    points: dict[str, PointDeck] = {}
    couplings: dict[str, CouplingDeck] = {}
    operation: OperationDeck
    response: ResponseDeck | None = None
    # external static forces (N) and moments (N m) on named DOFs, e.g. "g1:y" = "500 N"
    # (geardyn static and the misalignment loop; beside --load on the command line)
    loads: dict[str, float] = {}

    @field_validator("loads", mode="before")
    @classmethod
    def _loads_si(cls, loads: Any) -> dict[str, float]:
        from .units import to_si

        if not isinstance(loads, dict):
            raise ValueError("expected a table of DOF names and forces, e.g. "
                             "[loads] \"g1:y\" = \"500 N\"")
        out = {}
        for name, v in loads.items():
            unit = "N*m" if name.rsplit(":", 1)[-1].startswith("theta") else "N"
            if isinstance(v, bool) or not isinstance(v, (int, float, str)):
                raise ValueError(f"loads.{name} = {v!r}: expected a force (N) or, on a "
                                 "theta DOF, a moment (N m), e.g. '500 N'")
            try:
                x = float(v) if not isinstance(v, str) else to_si(v, unit)
            except ValueError as exc:
                raise ValueError(f"loads.{name}: {exc}") from None
            if not math.isfinite(x):
                raise ValueError(f"loads.{name} = {v!r}: expected a finite value")
            out[name] = x
        return out

    @model_validator(mode="after")
    def _one_mesh_per_pair(self):
        seen: dict[frozenset, str] = {}
        for name, m in self.meshes.items():
            pair = frozenset(m.gears)
            if pair in seen:
                raise ValueError(f"meshes.{name}.gears = {list(m.gears)!r}: expected each gear "
                                 f"pair in one mesh only (meshes.{seen[pair]} already meshes "
                                 "them)")
            seen[pair] = name
        return self


# ---------------------------------------------------------------------------------------
# Reading, overrides, errors


def _parse_value(text: str) -> Any:
    if _bracket_depth(text) > MAX_DEPTH:
        raise DeckError(f"--set value {show(text)}: lists or tables nested more than "
                        f"{MAX_DEPTH} deep")
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def apply_overrides(raw: dict, sets: list[str]) -> dict:
    """A copy of ``raw`` with each ``PATH=VALUE`` applied; ``*`` in PATH matches every key
    or list index at that level. VALUE is read as TOML when it can be, else as a string.
    ``raw`` is not modified: the tables on each overridden path are copied on the way down
    (copy-on-write), the rest is shared with ``raw``."""
    out = dict(raw)
    for item in sets:
        if "=" not in item:
            raise DeckError(f"--set {show(item)}: expected PATH=VALUE, e.g. bearings.b1.scale=10")
        path, text = item.split("=", 1)
        _set_one(out, path, _parse_value(text.strip()))
    return out


def apply_values(raw: dict, sets: Iterable[tuple[str, Any]]) -> dict:
    """``apply_overrides`` of (PATH, value) pairs whose values are already read: a number,
    string or boolean, or a list or table of them (tuples are taken as lists, table keys
    as strings, as TOML reads them). What a study variant sets, without writing each
    value as TOML and reading it back (the same deck: floats round-trip exactly)."""
    out = dict(raw)
    for path, value in sets:
        value = _as_toml(value)
        if nesting_depth(value, MAX_DEPTH) > MAX_DEPTH:
            raise DeckError(f"--set value of {shorten(path)}: lists or tables nested more "
                            f"than {MAX_DEPTH} deep")
        _set_one(out, path, value)
    return out


def _set_one(out: dict, path: str, value: Any) -> None:
    """Set ``value`` at the dotted ``path`` of ``out`` (copy-on-write); DeckError when the
    path matches nothing."""
    if _set_path(out, path.strip().split("."), value, path) == 0:
        raise DeckError(f"--set {shorten(path)}: matches nothing in the deck")


def _as_toml(v: Any) -> Any:
    """``v`` as TOML reads a value: tuples as lists, table keys as strings, floats (numpy's
    too) as floats."""
    if isinstance(v, float):
        return float(v)
    if isinstance(v, list | tuple):
        return [_as_toml(x) for x in v]
    if isinstance(v, dict):
        return {str(k): _as_toml(x) for k, x in v.items()}
    return v


def _set_path(node: Any, keys: list[str], value: Any, path: str, at: tuple = ()) -> int:
    """Set ``value`` at ``keys`` below ``node`` (reached by the deck keys ``at``); the
    number of places set. A missing table on the way is created when the schema has a
    table of that name there (``meshes.m12.ltca``, ``loads``), not for a missing entry of
    a named table (``bearings.b7``: a typo is named instead)."""
    key, rest = keys[0], keys[1:]
    if isinstance(node, list):
        idx = range(len(node)) if key == "*" else [_index(key, len(node), path)]
        if not rest:
            for i in idx:
                node[i] = value
            return len(idx)
        return sum(_set_path(_own(node, i), rest, value, path, (*at, i)) for i in idx)
    if not isinstance(node, dict):
        raise DeckError(f"--set {shorten(path)}: {show(key)} is below a value, not a table")
    if key == "*":
        if not rest:
            for k in node:
                node[k] = value
            return len(node)
        return sum(_set_path(_own(node, k), rest, value, path, (*at, k)) for k in list(node))
    if not rest:
        node[key] = value
        return 1
    if key not in node:
        holder = _model_at((*at, key))
        if holder is not None and key in holder.model_fields and \
                _unwrap(holder.model_fields[key].annotation)[0] in ("dict", "model"):
            node[key] = {}  # a table the schema has here, absent from the deck
        else:
            close = difflib.get_close_matches(key, list(node), n=1)
            there = ", ".join(list(node)[:12]) + (", ..." if len(node) > 12 else "")
            hint = (f" (did you mean '{close[0]}'?)" if close
                    else f" (there: {there or 'nothing'})")
            raise DeckError(f"--set {shorten(path)}: no {show(key)} in the deck{hint}")
    return _set_path(_own(node, key), rest, value, path, (*at, key))


def _own(parent: dict | list, key) -> Any:
    """Replace the container at parent[key] by a shallow copy and return it."""
    child = parent[key]
    if isinstance(child, dict):
        child = parent[key] = dict(child)
    elif isinstance(child, list):
        child = parent[key] = list(child)
    return child


def _index(key: str, n: int, path: str) -> int:
    try:
        i = int(key)
    except ValueError:
        raise DeckError(f"--set {shorten(path)}: {show(key)} must be a list index "
                        f"0..{n - 1} or '*'") from None
    if not 0 <= i < n:
        raise DeckError(f"--set {shorten(path)}: index {i} outside 0..{n - 1}")
    return i


def _unwrap(ann: Any) -> tuple[str, Any]:
    """('dict' | 'list' | 'model' | 'leaf', inner type) of a field annotation."""
    origin = typing.get_origin(ann)
    if origin is dict:
        return "dict", typing.get_args(ann)[1]
    if origin is list:
        return "list", typing.get_args(ann)[0]
    if isinstance(ann, type) and issubclass(ann, BaseModel):
        return "model", ann
    for arg in typing.get_args(ann):
        kind, inner = _unwrap(arg)
        if kind != "leaf":
            return kind, inner
    return "leaf", ann


def _model_at(loc: tuple) -> type[BaseModel] | None:
    """The schema class that holds the last key of ``loc``."""
    cur: Any = Deck
    skip_next = False
    for part in loc[:-1]:
        if skip_next:  # a dict key or list index
            skip_next = False
            continue
        if not (isinstance(cur, type) and issubclass(cur, BaseModel)):
            return None
        field = cur.model_fields.get(str(part))
        if field is None:
            return None
        kind, cur = _unwrap(field.annotation)
        skip_next = kind in ("dict", "list")
    return cur if isinstance(cur, type) and issubclass(cur, BaseModel) and not skip_next else None


def _loc_str(loc: tuple) -> str:
    return ".".join(shorten(str(p)) if re.fullmatch(r"[\w-]+", str(p)) else show(str(p))
                    for p in loc)


def _fix_loc(loc: tuple, raw: Any = None) -> tuple:
    """Drop the pseudo-keys pydantic adds for dict/list/union levels (a key of the deck
    itself is kept, even one like '[/]')."""
    out, node = [], raw
    for p in loc:
        is_key = isinstance(node, dict) and p in node or (
            isinstance(node, list) and isinstance(p, int) and 0 <= p < len(node))
        if is_key:
            out.append(p)
            node = node[p]
        elif not (isinstance(p, str) and ("[" in p or p.startswith("function-"))):
            out.append(p)
            node = None
    return tuple(out)


def _expected(err: Mapping[str, Any]) -> str:
    """What pydantic's error says is expected, worded 'expected ...'."""
    ctx, kind = err.get("ctx") or {}, err["type"]
    if kind in ("too_short", "too_long"):
        n = ctx.get("min_length" if kind == "too_short" else "max_length")
        word = "at least" if kind == "too_short" else "at most"
        entries = "entry" if n == 1 else "entries"
        return f"expected {word} {n} {entries}, got {ctx.get('actual_length')}"
    if kind in ("dict_type", "model_type"):
        return "expected a table"
    if kind in ("list_type", "tuple_type"):
        return "expected a list"
    msg = err["msg"].removeprefix("Value error, ")
    if msg.startswith("Input should be "):
        rest = msg.removeprefix("Input should be ")
        msg = "expected " + ("a value " if rest.startswith(("greater", "less")) else "") + rest
    return msg


def _format_error(exc: ValidationError, raw: dict) -> str:
    errs = exc.errors()
    # An unknown key first: a misspelt key also makes its right spelling 'missing'.
    err = next((e for e in errs if e["type"] == "extra_forbidden"), errs[0])
    loc = _fix_loc(err["loc"], raw)
    where = _loc_str(loc)
    if err["type"] == "extra_forbidden":
        cls = _model_at(loc)
        valid = list(cls.model_fields) if cls else []
        close = difflib.get_close_matches(str(loc[-1]), valid, n=1, cutoff=0.5)
        hint = f"; did you mean '{close[0]}'?" if close else ""
        return f"{where or '(top)'}: unknown key{hint} (valid keys: {', '.join(valid)})"
    if err["type"] == "missing":
        return f"{where}: missing field (required)"
    value = err.get("input")
    msg = _expected(err)
    if isinstance(value, dict | list):
        if re.match(r"[\w.]+ = ", msg):  # a check across fields that names its field
            return f"{where}.{msg}" if where else msg
        return f"{where}: {msg}"
    return f"{where} = {show(value)}: {msg}"


def load_raw(path: str | Path) -> dict:
    """The deck file as a dict; DeckError if it cannot be read or is not TOML."""
    p = Path(path)
    try:
        size = p.stat().st_size
        if size > MAX_DECK_BYTES:
            raise DeckError(f"{p}: {size} bytes, expected a deck of at most {MAX_DECK_BYTES}")
        text = p.read_text(encoding="utf-8-sig")  # a UTF-8 byte order mark is allowed
    except FileNotFoundError:
        raise DeckError(f"{p}: no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise DeckError(f"{p}: cannot read it ({exc})") from None
    return loads_toml(text, str(p))


MAX_DECK_BYTES = 10_000_000  # a gearbox deck is a few kB
MAX_DEPTH = 64  # tables and lists nested deeper than this are not a gearbox deck


def loads_toml(text: str, source: str = "deck") -> dict:
    """A TOML text as a dict; DeckError (one line) if it is not TOML or nests too deeply.

    Parameters
    ----------
    text : str
        The TOML document.
    source : str
        What to call it in the message.

    Returns
    -------
    dict
        The parsed document.
    """
    if _bracket_depth(text) > MAX_DEPTH:
        raise DeckError(f"{source}: tables or lists nested more than {MAX_DEPTH} deep")
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise DeckError(f"{source}: not valid TOML: {exc}") from None
    except RecursionError:
        raise DeckError(f"{source}: tables or lists nested too deeply") from None


def _bracket_depth(text: str) -> int:
    """An upper bound of the nesting of inline tables and arrays (brackets in strings
    and comments count too, which only makes the bound larger)."""
    if len(text) < MAX_DEPTH or ("[" not in text and "{" not in text):
        return 0
    depth = deepest = 0
    for ch in text:
        if ch in "[{":
            depth += 1
            if depth > deepest:
                deepest = depth
        elif ch in "]}":
            depth = max(0, depth - 1)
    return deepest


def nesting_depth(obj: Any, limit: int = MAX_DEPTH) -> int:
    """Depth of nested dicts/lists of ``obj``, counted without recursion, up to ``limit``+1.

    Parameters
    ----------
    obj : object
        A parsed document.
    limit : int
        Stop counting beyond this depth.

    Returns
    -------
    int
        The depth (at most ``limit + 1``).
    """
    deepest, stack = 0, [(obj, 0)]
    while stack:
        o, d = stack.pop()
        if d > deepest:
            deepest = d
            if d > limit:
                return d
        if isinstance(o, dict):
            stack.extend((v, d + 1) for v in o.values())
        elif isinstance(o, list | tuple):
            stack.extend((v, d + 1) for v in o)
    return deepest


def parse_deck(raw: dict, changed: Collection[str] | None = None) -> Deck:
    """The schema-checked Deck of a deck dict; DeckError naming the first bad field.

    Values outside their possible range (geardyn.limits) are refused, values outside
    their usual range are warned about (UserWarning, one line each).

    ``changed``: the top-level tables in which ``raw`` can differ from a deck that
    parse_deck has already accepted (a study variant of its validated base). The schema
    still checks the whole deck; the nesting depth and the range checks look only at
    those tables, since every other value is one they have already passed (the deck's
    models are frozen and their validators only check, so a table's values depend on
    that table alone). Same result and the same first error as without ``changed``.
    """
    from .limits import check_ranges

    if _too_deep(raw, changed):
        raise DeckError(f"tables or lists nested more than {MAX_DEPTH} deep")
    try:
        deck = Deck.model_validate(raw)
    except ValidationError as exc:
        raise DeckError(_format_error(exc, raw)) from None
    except RecursionError:
        raise DeckError("tables or lists nested too deeply") from None
    try:
        check_ranges(deck, raw, only=changed)
    except ValueError as exc:
        raise DeckError(exc.args[-1]) from None
    return deck


_TABLE_ADAPTERS: dict = {}  # Deck field -> TypeAdapter of its annotation (the schema only)


def _table_adapter(name: str):
    """The pydantic TypeAdapter of top-level table ``name`` of the Deck schema: a pure
    function of the schema, built on first use."""
    ta = _TABLE_ADAPTERS.get(name)
    if ta is None:
        from pydantic import TypeAdapter

        info = Deck.model_fields[name]
        form: Any = Annotated[info.annotation, info]  # the field's type and constraints
        ta = _TABLE_ADAPTERS[name] = TypeAdapter(form)
    return ta


def parse_variant(raw: dict, base: Deck, changed: Collection[str],
                  paths: Collection[tuple[str, ...]] | None = None,
                  base_raw: dict | None = None) -> Deck:
    """``parse_deck(raw, changed)`` for a deck dict that differs from the accepted deck
    ``base`` (``raw`` made from its dump) in the top-level tables ``changed`` only.

    The schema validates the changed tables on their own; the other tables are ``base``'s
    own models (frozen: validated values that depend on their table alone), and the
    deck-level checks run on the whole deck; then the nesting-depth and range checks of
    ``parse_deck`` on the changed tables. Equal to ``parse_deck(raw, changed)``; on any
    schema error it calls ``parse_deck`` itself, so the error is the same too.

    ``paths``: the key paths (``*``: any key) at which ``raw`` was set (``--set``
    syntax split at the dots), when it is known that nothing else differs from the base's
    dump: the nesting-depth and range checks then look only at the values under those
    paths. Every other value is the base's own raw value, and a validated field depends
    on its own raw value alone (the models are frozen, their field validators convert
    one value and the model validators only check), so it passed with the base. Same
    result and the same first error (the checks keep their order).

    ``base_raw``: the dict ``base`` was parsed from, of which ``raw`` is a copy-on-write
    copy (``apply_overrides``): then the schema validates only what ``raw`` does not share
    with it, entry by entry and field by field (``_revalidate``), and takes the base's
    models for the rest."""
    fields = Deck.model_fields
    deep = _too_deep(raw, changed) if paths is None else _too_deep_at(raw, paths)
    if (not changed or any(k not in fields or k not in raw or k in _schema_parts(Deck)[2]
                           for k in changed)
            or any(k not in fields for k in raw) or deep):
        return parse_deck(raw, changed)
    try:
        values = {k: getattr(base, k) for k in fields}
        for k in changed:
            if base_raw is not None and k in base_raw:
                values[k] = _revalidate_table(k, getattr(base, k), base_raw[k], raw[k])
            else:
                values[k] = _table_adapter(k).validate_python(raw[k])
        deck = Deck.model_construct(_fields_set=set(base.model_fields_set), **values)
        for dec in Deck.__pydantic_decorators__.model_validators.values():
            if dec.info.mode == "after":
                dec.func(deck)
    except (ValidationError, ValueError, TypeError, RecursionError):
        return parse_deck(raw, changed)
    from .limits import check_ranges

    try:
        check_ranges(deck, raw, only=changed, paths=paths)
    except ValueError as exc:
        raise DeckError(exc.args[-1]) from None
    return deck


_FIELD_ADAPTERS: dict = {}  # (model class, field) -> TypeAdapter of the field (schema only)


def _field_adapter(model: type[BaseModel], name: str):
    """The pydantic TypeAdapter of field ``name`` of deck model ``model``, with the model's
    config (finite numbers): a pure function of the schema, built on first use."""
    ta = _FIELD_ADAPTERS.get((model, name))
    if ta is None:
        from pydantic import ConfigDict, TypeAdapter

        info = model.model_fields[name]
        form: Any = Annotated[info.annotation, info]
        if isinstance(info.annotation, type) and issubclass(info.annotation, BaseModel):
            ta = TypeAdapter(form)  # a model field: the model has its own config
        else:
            ta = TypeAdapter(form, config=ConfigDict(
                allow_inf_nan=model.model_config.get("allow_inf_nan", True)))
        _FIELD_ADAPTERS[(model, name)] = ta
    return ta


def _revalidate_table(name: str, base: Any, base_raw: Any, raw: Any) -> Any:
    """The validated top-level table ``name`` of ``raw``, a copy-on-write copy of the raw
    table ``base_raw`` that validated to ``base``: a table of entries (``bearings``) keeps
    the base's entry models where ``raw`` shares the entry's dict, and revalidates the
    others field by field (``_revalidate``); any other table is validated whole."""
    if raw is base_raw:
        return base
    ann = Deck.model_fields[name].annotation
    entry = typing.get_args(ann)[1] if typing.get_origin(ann) is dict else None
    if (isinstance(entry, type) and issubclass(entry, BaseModel) and isinstance(raw, dict)
            and isinstance(base_raw, dict) and isinstance(base, dict)
            and raw.keys() == base_raw.keys() == base.keys()):
        return {k: _revalidate(entry, base[k], base_raw[k], v) for k, v in raw.items()}
    if isinstance(base, BaseModel) and isinstance(raw, dict) and isinstance(base_raw, dict):
        return _revalidate(type(base), base, base_raw, raw)
    return _table_adapter(name).validate_python(raw)


def _revalidate(model: type[BaseModel], base: BaseModel, base_raw: Any, raw: Any
                ) -> BaseModel:
    """``model.model_validate(raw)`` for a copy-on-write copy ``raw`` of the dict
    ``base_raw`` that validated to ``base``: a field whose raw value is the very object of
    ``base_raw`` keeps the base's value (a field's value depends on its own raw value
    alone: frozen models, one-value field validators, model validators that only check),
    a nested model whose dict was copied is revalidated the same way, any other field
    through its own TypeAdapter; then the model's checks. Raises what validation raises
    (the caller falls back to the whole schema, for its message)."""
    if raw is base_raw:
        return base
    fields, checks, own = _schema_parts(model)
    if (type(raw) is not dict or type(base_raw) is not dict or checks is None
            or not raw.keys() >= base_raw.keys() or not fields.issuperset(raw)):
        return model.model_validate(raw)  # new or removed keys, other model validators
    update = {}
    for name, v in raw.items():
        bv = base_raw.get(name, _MISSING)
        if v is bv:
            continue
        if name in own:
            return model.model_validate(raw)
        old = getattr(base, name)
        if isinstance(old, BaseModel) and type(v) is dict and type(bv) is dict:
            update[name] = _revalidate(type(old), old, bv, v)
        else:
            update[name] = _field_adapter(model, name).validate_python(v)
    out = base.model_copy(update=update)  # fields set: the base's and the updated
    for check in checks:
        check(out)
    return out


_SCHEMA_PARTS: dict = {}


def _schema_parts(model: type[BaseModel]) -> tuple[frozenset, list | None, set[str]]:
    """(field names, the model's "after" validators or None when it has others, the fields
    a @field_validator reads) of a deck model: a pure function of the schema."""
    parts = _SCHEMA_PARTS.get(model)
    if parts is None:
        decs = list(model.__pydantic_decorators__.model_validators.values())
        checks = ([d.func for d in decs] if all(d.info.mode == "after" for d in decs)
                  else None)
        parts = _SCHEMA_PARTS[model] = (frozenset(model.model_fields), checks,
                                        _field_validated(model))
    return parts


_MISSING = object()


def _field_validated(model: type[BaseModel]) -> set[str]:
    """The fields of ``model`` that a ``@field_validator`` of the model converts or checks
    (``Deck.loads``): a TypeAdapter of the field's annotation alone would skip it."""
    return {f for dec in model.__pydantic_decorators__.field_validators.values()
            for f in dec.info.fields}


def _too_deep_at(raw: dict, paths: Collection[tuple[str, ...]]) -> bool:
    """``_too_deep`` of a deck dict made from an accepted deck's dump by setting values at
    the key ``paths`` (``*``: every key or index there): only the values set there can
    nest deeper than the base did."""
    for p in paths:
        nodes: list = [raw]
        for key in p:
            below: list = []
            for n in nodes:
                if isinstance(n, dict):
                    below.extend(n.values() if key == "*" else [n[key]] if key in n else [])
                elif isinstance(n, list):
                    below.extend(n if key == "*" else
                                 [n[int(key)]] if key.lstrip("-").isdigit()
                                 and -len(n) <= int(key) < len(n) else [])
            nodes = below
        if any(len(p) + nesting_depth(n, MAX_DEPTH - len(p)) > MAX_DEPTH for n in nodes):
            return True
    return False


def _too_deep(raw: dict, changed: Collection[str] | None) -> bool:
    """Whether ``raw`` nests deeper than MAX_DEPTH; with ``changed`` (see parse_deck) only
    those tables are counted (one level below the deck), the rest having passed."""
    if changed is None:
        return nesting_depth(raw) > MAX_DEPTH
    return any(1 + nesting_depth(raw[k], MAX_DEPTH - 1) > MAX_DEPTH
               for k in changed if k in raw)


def to_gearbox(deck: Deck, base: tuple[Deck, gm.Gearbox] | None = None) -> gm.Gearbox:
    """The validated Gearbox a deck describes (SI units).

    ``base``: an accepted deck and its Gearbox (a study's base); the Gearbox's materials,
    shafts, disks, meshes and bearings (by table or entry) and its gears (made from the
    deck's gears and shafts tables, its most expensive part) are the base Gearbox's
    objects where the deck's tables or entries they are made from are the base deck's own
    objects (``parse_variant`` keeps them), so they are equal, as are any warnings, given
    with the base. The model checks run on the whole Gearbox either way."""
    # the base Gearbox's objects for the deck tables and entries that are the base deck's
    # own objects (parse_variant keeps them): equal, as are any warnings, given with the
    # base; not where an LTCA runs (the base Gearbox holds its results)
    if base is not None and any("ltca" in (m.stiffness, m.ste) for m in deck.meshes.values()):
        base = None

    def same(table: str) -> bool:
        return base is not None and getattr(deck, table) is getattr(base[0], table)

    mats = dict(base[1].materials) if base is not None and same("materials") else {
        n: gm.Material(n, m.youngs_modulus, m.poisson_ratio, m.density,
                       m.shear_modulus or m.youngs_modulus / (2.0 * (1.0 + m.poisson_ratio)))
        for n, m in deck.materials.items()
    }
    shafts = dict(base[1].shafts) if base is not None and same("shafts") else {
        n: gm.Shaft(n, s.material,
                    tuple(gm.Section(c.length, c.outer_diameter, c.inner_diameter, c.elements)
                          for c in s.sections),
                    s.position, s.z0)
        for n, s in deck.shafts.items()
    }
    gears = {}
    reused = same("gears") and same("shafts")
    if reused:
        assert base is not None
        gears = dict(base[1].gears)
    for n, g in ({} if gears else deck.gears).items():
        if g.module_type == "transverse":
            mn, an = normal_from_transverse(g.module, g.pressure_angle, g.helix_angle)
        else:
            mn, an = g.module, g.pressure_angle
        if g.rack_profile is None:
            rack = THESIS_RACK if g.rack == "transverse" else ISO_RACK
        else:
            try:
                rack = basic_rack(g.rack_profile.model_dump(), plane=g.rack)
            except GeometryError as exc:
                raise DeckError(f"gears.{n}.rack_profile: {exc}") from None
            if rack.protuberance > 0:
                import warnings

                warnings.warn(f"gears.{n}.rack_profile.protuberance = {rack.protuberance:g}: "
                              "generated with the protuberance flank parallel to the tool's "
                              "flank and a sharp step to it (no protuberance angle is given): "
                              "the flank is undercut by the protuberance above the fillet, "
                              "and the form circle is where the step's corner leaves the "
                              "involute", UserWarning, stacklevel=2)
        geo = GearGeometry(g.teeth, mn, an, g.helix_angle, g.hand, g.face_width, g.profile_shift,
                           rack)
        if rack.protuberance > 0:
            try:
                geo.protuberance_corner(2)  # what the protuberance does to the flank
            except GeometryError as exc:
                raise DeckError(f"gears.{n}.rack_profile: {exc}") from None
        material = g.material or (deck.shafts[g.shaft].material if g.shaft in deck.shafts else "")
        inertia = None
        if g.mass is not None:  # the schema checked that all three are given
            assert g.polar_inertia is not None and g.diametral_inertia is not None
            inertia = (g.mass, g.polar_inertia, g.diametral_inertia)
        gears[n] = gm.Gear(n, g.shaft, g.position, g.node, geo, g.bore_radius or 0.0,
                           material, g.modifications(geo), inertia, g.integral)
    meshes = {}
    for n, m in deck.meshes.items():
        if base is not None and base[0].meshes.get(n) is m:
            meshes[n] = base[1].meshes[n]
            continue
        want_k, want_e = m.stiffness == "ltca", m.ste == "ltca"
        req = None
        # an [meshes.NAME.ltca] table given with numeric stiffness and STE still sets the
        # options of the analyses that run this mesh's LTCA (`geardyn static --ltca`)
        if want_k or want_e or "ltca" in m.model_fields_set:
            o = m.ltca
            mis = o.misalignment
            if mis is None:
                mis = "system" if want_k else "none"
            req = gm.LtcaRequest(want_k, want_e, o.teeth_only, o.orders, o.slices, o.positions,
                                 o.face_coupling, mis, o.body_axial, o.body_spread)
        ste = [] if isinstance(m.ste, str) else m.ste  # "ltca": computed later
        meshes[n] = gm.Mesh(
            n, m.gears, 1.0 if isinstance(m.stiffness, str) else m.stiffness, m.alpha,
            m.torque_direction,
            tuple(gm.SteHarmonic(h.order, h.amplitude, h.phase) for h in ste),
            None if m.phase == "auto" else m.phase, m.gamma, req, m.damping,
            backlash=m.backlash,
            stiffness_variation=m.stiffness_variation if isinstance(m.stiffness_variation, str)
            else tuple((h.order, h.amplitude, h.phase) for h in m.stiffness_variation))
    bearings = {
        n: base[1].bearings[n] if base is not None and base[0].bearings.get(n) is b else
        gm.Bearing(n, b.shaft, b.position, b.node,
                   (b.kx, b.ky, b.kz, b.k_theta_x, b.k_theta_y, b.k_theta_z), b.scale,
                   (b.cx, b.cy, b.cz, b.c_theta_x, b.c_theta_y, b.c_theta_z),
                   b.outer, b.outer_position, b.outer_node)
        for n, b in deck.bearings.items()
    }
    disks = (dict(base[1].disks) if base is not None and same("disks") and same("materials")
             else {n: _disk(n, d, deck) for n, d in deck.disks.items()})
    couplings = {}
    for n, c in deck.couplings.items():
        k, cd = c.matrices()
        couplings[n] = gm.Coupling(n, c.shaft, c.position, c.node, k, cd, c.to, c.to_position,
                                   c.to_node)
    op = gm.Operation(deck.operation.input_shaft, deck.operation.torque, deck.operation.direction,
                      deck.operation.output_shaft)
    opts = gm.ModelOptions(deck.model.convention, deck.model.mass, deck.model.shear_constant)
    response = None
    if base is not None and deck.response is base[0].response:
        response = base[1].response  # the base's own table: the same Response
    elif deck.response is not None:
        r, sp = deck.response, deck.response.speed
        import numpy as np

        response = gm.Response(
            tuple(np.linspace(sp.start, sp.stop, sp.count).tolist()),
            tuple(r.damping) if isinstance(r.damping, list) else (r.damping,),
            (r.rayleigh.alpha, r.rayleigh.beta) if r.rayleigh else None,
            r.modes, r.combine, r.solver, tuple(r.dofs), r.model, r.harmonics,
            r.reduced_modes,
        )
    gb = gm.Gearbox(deck.name, mats, shafts, gears, meshes, bearings, op, opts, response,
                    disks, couplings, dict(deck.loads),
                    {n: gm.Point(n, p.shaft, p.position, p.node) for n, p in deck.points.items()})
    try:
        if any(m.ltca is not None and m.ltca.wanted for m in gb.meshes.values()):
            from .model.ltca_handover import apply_ltca

            validate(dataclasses.replace(gb, response=None))  # geometry first
            gb = apply_ltca(gb)
        # the pair checks (ISO 21771: meshability, interference, contact ratio) depend on
        # the two gears of each mesh only: with the base's gears in the base's pairs they
        # passed with the base
        same_pairs = (reused and [m.gears for m in deck.meshes.values()]
                      == [m.gears for m in base[0].meshes.values()]) if base else False
        return validate(gb, geometry_checked=same_pairs)
    except gm.ModelError as exc:
        expected = exc.expected
        if not expected.startswith("expected"):
            expected = "expected " + expected
        raise DeckError(f"{exc.field} = {show(exc.value)}: {expected}") from None


def _disk(name: str, d: DiskDeck, deck: Deck) -> gm.Disk:
    """The model Disk of a deck disk: given data, or the annulus of its geometry
    (``fe.rigid.gear_mass`` with the outer and inner radii: m, I_d, I_p)."""
    if d.mass is not None:  # the schema checked that all three are given
        assert d.polar_inertia is not None and d.diametral_inertia is not None
        m, ip, idia = d.mass, d.polar_inertia, d.diametral_inertia
    else:
        from .fe.rigid import gear_mass

        # the schema checked that the geometry is complete without the data
        assert d.outer_diameter is not None and d.width is not None
        if d.material is None or d.material not in deck.materials:
            close = difflib.get_close_matches(d.material or "", list(deck.materials), n=1)
            hint = f"; did you mean '{close[0]}'?" if close else ""
            raise DeckError(f"disks.{name}.material = {d.material!r}: expected the name of a "
                            f"material ({', '.join(sorted(deck.materials))}){hint}")
        mm = gear_mass(deck.materials[d.material].density, d.outer_diameter / 2.0,
                       d.inner_diameter / 2.0, d.width)
        m, idia, ip = float(mm[0, 0]), float(mm[3, 3]), float(mm[5, 5])
    return gm.Disk(name, d.shaft, d.position, d.node, m, ip, idia, d.offset)


def load_gearbox(path: str | Path, sets: list[str] | None = None) -> gm.Gearbox:
    """Read, override, validate: the Gearbox of the deck at ``path``."""
    raw = apply_overrides(load_raw(path), sets or [])
    return to_gearbox(parse_deck(raw))
