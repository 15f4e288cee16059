"""Parameters of the Prius power-split plant (HFM), in SI units, with their sources.

The paper's HFM is a 2015 Toyota Prius Plug-in (third-generation power-split powertrain); this
project builds its own model from public figures (``docs/prius.md`` sections 1 and 2, where the
sources and the defaults are listed). Every figure below names its source; figures marked
*calibrated* were chosen inside the published range so that the validation figures (0-97 km/h time,
identified lag) come out right, and *design* marks a choice of this model (controller gains,
actuator lags) that no public source gives.

Sources (abbreviations used in the comments):
    maker   Toyota 2015 Prius Plug-in Hybrid specifications (curb mass, tyre, ratios, motor ratings)
    FASTSim NREL FASTSim vehicle database (2016 Prius Two; 2017 Prius Prime)
    EPA     US EPA test procedures (test mass = curb mass + 300 lb)
    Ploeg   Ploeg et al. 2011, road tests of a Prius used for ACC (lag ~0.1 s, delay ~0.2 s)
    std     standard physical constant / textbook value
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field, fields
from typing import TYPE_CHECKING, Any

from sumo_acc.errors import UserInputError
from sumo_acc.params import ACCParams, is_multiple
from sumo_acc.validation import check_delay_bound

if TYPE_CHECKING:
    from sumo_acc.plants.prius.plant import PriusPlant

MODEL_DT = 0.01  # the HFM's integration step (100 Hz, docs/prius.md section 7) [s]
DEFAULT_DELAY = 0.2  # actuation delay of the paper's HFM (docs/prius.md section 2) [s]
RPM = math.pi / 30.0  # one revolution per minute [rad/s]


@dataclass(frozen=True)
class PriusParams:
    """Everything the HFM needs, validated at construction (one-line ``UserInputError``).

    The default engine efficiency is a Willans line: fuel power = (T + T_f(w)) w / eta_ind with
    friction torque T_f = c0 + c1 w; with the defaults the peak brake efficiency is about 0.40 near
    2,000-3,000 rpm at full load (published: 0.38-0.40; docs/prius.md section 4).
    """

    # --- vehicle and road load ---------------------------------------------------------------
    mass: float = 1576.0  # test mass: 1,440 kg curb (maker) + 136 kg (EPA 300 lb) [kg]
    wheel_inertia: float = 3.2  # four wheels and tyres, 0.8 kg m^2 each (std, 15-inch) [kg m^2]
    mg2_inertia: float = 0.025  # MG2 rotor (design estimate; reflected ~19 kg) [kg m^2]
    # drag: FASTSim 2017 Prius Prime, between the maker's 0.25 and FASTSim 2016's 0.306 [-]
    cd: float = 0.27
    frontal_area: float = 2.22  # FASTSim 2016 Prius Two [m^2]
    crr: float = 0.0064  # rolling resistance coefficient, FASTSim 2016 Prius Two [-]
    wheel_radius: float = 0.317  # 195/65R15 rolling radius, FASTSim [m]
    final_drive: float = 3.267  # final drive ratio, maker [-]
    final_drive_eff: float = 0.97  # gear mesh efficiency of counter gear + final drive (std) [-]
    air_density: float = 1.2  # std [kg/m^3]
    gravity: float = 9.81  # std [m/s^2]
    brake_force_max: float = 15000.0  # friction brakes, ~1 g at test mass (std) [N]

    # --- planetary gear (power-split device) --------------------------------------------------
    z_sun: int = 30  # sun (MG1) teeth, maker [-]
    z_ring: int = 78  # ring (wheels, MG2) teeth, maker [-]

    # --- engine 2ZR-FXE (1.8 L Atkinson) -------------------------------------------------------
    engine_speed_pts: tuple[float, ...] = tuple(r * RPM for r in (1000, 2000, 3000, 4000, 5200))
    # full-load torque at those speeds: 142 N m at 4,000 rpm and 73 kW at 5,200 rpm (maker); the
    # low-speed points follow the usual shape of an Atkinson-cycle torque curve (design) [N m]
    engine_torque_pts: tuple[float, ...] = (105.0, 122.0, 136.0, 142.0, 134.0)
    engine_eta_ind: float = 0.44  # Willans indicated eff. (calibrated: peak brake eff. 0.40) [-]
    engine_friction_c0: float = 12.0  # Willans friction torque, constant (calibrated) [N m]
    engine_friction_c1: float = 0.012  # Willans friction, speed part (calibrated) [N m s/rad]
    # lowest running speed on the operating line (maker: idle about 1,000 rpm) [rad/s]
    engine_speed_min: float = 1000 * RPM
    engine_speed_fire: float = 800 * RPM  # cranking speed where fuel is injected (design) [rad/s]
    engine_ool_load: float = 0.9  # operating line at 90 % of full-load torque (design) [-]
    engine_speed_tau: float = 0.5  # engine speed response under MG1 speed control (design) [s]
    engine_torque_tau: float = 0.15  # engine torque build-up, manifold filling (design) [s]
    engine_power_min: float = 6000.0  # least power the EMS asks of a running engine (design) [W]
    fuel_lhv: float = 43.0e6  # gasoline lower heating value (std, 42.6-43.5 MJ/kg) [J/kg]

    # --- motor-generators ----------------------------------------------------------------------
    mg1_power_max: float = 42000.0  # MG1 rating, maker [W]
    mg1_torque_max: float = 80.0  # design; MG1 reacts 142 N m x 30/108 = 39 N m [N m]
    mg1_speed_max: float = 10000 * RPM  # MG1 top speed (maker, third generation) [rad/s]
    mg1_eff: float = 0.90  # MG1 + inverter efficiency, both directions (std) [-]
    mg2_power_max: float = 60000.0  # MG2 rating, maker [W]
    mg2_torque_max: float = 207.0  # MG2 peak torque, maker [N m]
    mg2_ratio: float = 2.636  # MG2 reduction gear to the ring gear, maker [-]
    mg2_eff: float = 0.92  # MG2 + inverter efficiency, both directions (std) [-]
    mg2_tau: float = 0.02  # MG2 torque response incl. driveline (design) [s]
    brake_tau: float = 0.08  # friction brake hydraulic response (design) [s]
    converter_eff: float = 0.98  # boost converter between battery and the motor bus (std) [-]
    regen_fade_low: float = 1.0  # below this speed no regeneration (design) [m/s]
    regen_fade_high: float = 3.0  # above this speed full regeneration (design) [m/s]

    # --- battery (Li-ion, 4.4 kWh, 207 V nominal: maker) -----------------------------------------
    battery_capacity_ah: float = 21.5  # 56 cells x 3.7 V x 21.5 Ah = 4.45 kWh (maker) [A h]
    battery_voc_empty: float = 190.0  # open-circuit voltage at SOC 0, 56 x 3.39 V (std Li-ion) [V]
    battery_voc_full: float = 224.0  # open-circuit voltage at SOC 1, 56 x 4.0 V (std Li-ion) [V]
    battery_resistance: float = 0.10  # pack internal resistance, ~1.8 mOhm/cell (std) [Ohm]
    # discharge limit: published 25-40 kW; calibrated on the 0-97 km/h time (docs/prius.md 9) [W]
    battery_discharge_max: float = 27000.0
    battery_charge_max: float = 30000.0  # charge power limit (design, within the pack rating) [W]
    aux_power: float = 300.0  # 12 V auxiliaries drawn from the battery (std) [W]

    # --- energy management (rule-based CD-CS, docs/prius.md section 5) -------------------------
    soc_min: float = 0.20  # lowest usable state of charge (design) [-]
    soc_cs: float = 0.25  # CD -> CS switch: charge sustained around this SOC (design) [-]
    soc_max: float = 0.90  # highest usable state of charge; no regeneration above (design) [-]
    soc0: float = 0.85  # initial state of charge: fully charged plug-in, CD mode (design) [-]
    ev_speed_max: float = 100.0 / 3.6  # CD electric top speed, maker (62 mph) [m/s]
    ev_speed_hyst: float = 5.0 / 3.6  # engine stops below ev_speed_max minus this (design) [m/s]
    ev_on_frac: float = 0.95  # engine starts above this share of the electric force capability [-]
    ev_off_frac: float = 0.70  # engine may stop below this share (hysteresis, design) [-]
    cs_power_on: float = 12000.0  # CS: engine starts above this wheel power + charge power [W]
    cs_power_off: float = 7000.0  # CS: engine may stop below this (design) [W]
    cs_soc_gain: float = 400000.0  # CS: charge power per unit SOC below soc_cs (design) [W]
    cs_charge_max: float = 15000.0  # CS: largest charging power asked of the engine (design) [W]
    engine_min_on: float = 2.0  # engine stays on at least this long after a start (design) [s]
    engine_min_off: float = 1.0  # engine stays off at least this long after a stop (design) [s]
    path_eff: float = 0.90  # EMS estimate of engine-to-wheel efficiency (design) [-]

    # --- low-level controller (docs/prius.md section 6: PI on u - a + road-load feedforward) -----
    llc_kp: float = 0.4  # proportional gain on the acceleration error (design) [-]
    llc_ki: float = 9.0  # integral gain on the acceleration error (design) [1/s]

    def __post_init__(self) -> None:
        self._check_numbers()
        self._check_relations()

    def _check_numbers(self) -> None:
        """Every scalar finite and > 0 (aux_power >= 0); efficiencies and shares at most 1."""
        name = type(self).__name__
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, tuple):
                continue
            if not (isinstance(value, (int, float)) and math.isfinite(value)):
                raise UserInputError(f"{name}.{f.name} must be a finite number, got {value!r}")
            if f.name not in ("aux_power",) and value <= 0:
                raise UserInputError(f"{name}.{f.name} must be > 0, got {value!r}")
        if self.aux_power < 0:
            raise UserInputError(f"{name}.aux_power must be >= 0, got {self.aux_power!r}")
        for key in (
            "final_drive_eff",
            "mg1_eff",
            "mg2_eff",
            "converter_eff",
            "engine_eta_ind",
            "engine_ool_load",
            "path_eff",
            "ev_on_frac",
            "ev_off_frac",
        ):
            if getattr(self, key) > 1.0:
                raise UserInputError(f"{name}.{key} must lie in (0, 1], got {getattr(self, key)!r}")

    def _check_relations(self) -> None:
        """Orderings between fields (SOC window, hystereses, gear, engine curve)."""
        name = type(self).__name__
        if not 0.0 < self.soc_min < self.soc_cs < self.soc_max < 1.0:
            raise UserInputError(
                f"{name}: SOC limits must satisfy 0 < soc_min < soc_cs < soc_max < 1, got "
                f"soc_min={self.soc_min}, soc_cs={self.soc_cs}, soc_max={self.soc_max}"
            )
        if not self.soc_min <= self.soc0 <= self.soc_max:
            raise UserInputError(
                f"{name}.soc0 must lie in [soc_min, soc_max] = [{self.soc_min}, {self.soc_max}], "
                f"got {self.soc0}"
            )
        if self.ev_off_frac >= self.ev_on_frac:
            raise UserInputError(
                f"{name}: ev_off_frac ({self.ev_off_frac}) must be below ev_on_frac "
                f"({self.ev_on_frac})"
            )
        if self.cs_power_off >= self.cs_power_on:
            raise UserInputError(
                f"{name}: cs_power_off ({self.cs_power_off}) must be below cs_power_on "
                f"({self.cs_power_on})"
            )
        if self.battery_voc_empty >= self.battery_voc_full:
            raise UserInputError(f"{name}: battery_voc_empty must be below battery_voc_full")
        if self.regen_fade_low >= self.regen_fade_high:
            raise UserInputError(f"{name}: regen_fade_low must be below regen_fade_high")
        if self.engine_speed_fire >= self.engine_speed_min:
            raise UserInputError(f"{name}: engine_speed_fire must be below engine_speed_min")
        zs, zr = self.z_sun, self.z_ring
        if not isinstance(zs, int) or not isinstance(zr, int) or zr <= zs:
            raise UserInputError(
                f"{name}: z_sun and z_ring must be integers with z_ring > z_sun, got {zs}, {zr}"
            )
        ws, ts = self.engine_speed_pts, self.engine_torque_pts
        if len(ws) != len(ts) or len(ws) < 2:
            raise UserInputError(
                f"{name}: engine_speed_pts and engine_torque_pts need the same length >= 2"
            )
        positive = all(math.isfinite(x) and x > 0 for x in ws + ts)
        if not positive or any(b <= a for a, b in zip(ws, ws[1:], strict=False)):
            raise UserInputError(
                f"{name}: engine_speed_pts must increase and all torque points be > 0"
            )
        if self.engine_speed_min < ws[0] or self.engine_speed_min >= ws[-1]:
            raise UserInputError(f"{name}: engine_speed_min must lie within engine_speed_pts")
        if self.regen_fade_high > self.ev_speed_max:
            raise UserInputError(f"{name}: regen_fade_high must be below ev_speed_max")

    # --- derived quantities ------------------------------------------------------------------
    @property
    def k_ring(self) -> float:
        """Ring gear speed per vehicle speed, final_drive / wheel_radius [rad/m]."""
        return self.final_drive / self.wheel_radius

    @property
    def mass_eff(self) -> float:
        """Mass plus the rotating inertia of wheels and MG2 reflected to the road [kg]."""
        r = self.wheel_radius
        g = self.k_ring * self.mg2_ratio
        return self.mass + self.wheel_inertia / r**2 + self.mg2_inertia * g**2

    @property
    def battery_capacity_c(self) -> float:
        """Battery charge capacity [C]."""
        return self.battery_capacity_ah * 3600.0

    @property
    def engine_power_max(self) -> float:
        """Highest full-load power over the torque curve's breakpoints [W]."""
        pts = zip(self.engine_speed_pts, self.engine_torque_pts, strict=True)
        return max(w * t for w, t in pts)


def check_delay(delay: float) -> float:
    """Return ``delay`` [s] if it is >= 0 and a multiple of the 10 ms model step, else raise."""
    if not (isinstance(delay, (int, float)) and math.isfinite(delay) and delay >= 0):
        raise UserInputError(f"HFM delay must be a finite number of seconds >= 0, got {delay!r}")
    if not is_multiple(float(delay), MODEL_DT):
        raise UserInputError(
            f"HFM delay ({delay} s) must be a multiple of the model step {MODEL_DT} s (100 Hz)"
        )
    return float(delay)


def _prius_field(name: str, help_text: str, unit: str) -> Any:
    """A field of :class:`HFMConfig` defaulting to the :class:`PriusParams` figure of ``name``."""
    return field(default=getattr(PriusParams, name), metadata={"help": help_text, "unit": unit})


@dataclass(frozen=True)
class RoadLoad:
    """Road grade and headwind the HFM drives in (docs/prius.md section 3.1).

    The grade [%] at road position s [m] is ``grade_pct + grade_amp_pct sin(2 pi s /
    grade_wavelength)`` (a constant slope plus rolling hills); ``headwind`` [m/s] blows against
    the car (negative: a tailwind). The defaults are the flat road in still air.
    """

    grade_pct: float = 0.0  # mean grade [%] (> 0 uphill)
    grade_amp_pct: float = 0.0  # amplitude of the hills [%]
    grade_wavelength: float = 1000.0  # length of one hill [m]
    headwind: float = 0.0  # [m/s]

    def __post_init__(self) -> None:
        for name in ("grade_pct", "grade_amp_pct", "headwind"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value)):
                raise UserInputError(f"HFMConfig.{name} must be a finite number, got {value!r}")
        if abs(self.grade_pct) + abs(self.grade_amp_pct) > MAX_GRADE_PCT:
            raise UserInputError(
                f"HFMConfig: |grade_pct| + |grade_amp_pct| must be at most {MAX_GRADE_PCT:g} % "
                f"(the steepest public roads), got {self.grade_pct:g} and {self.grade_amp_pct:g}"
            )
        if abs(self.headwind) > MAX_WIND:
            raise UserInputError(
                f"HFMConfig.headwind must be within +-{MAX_WIND:g} m/s (a storm), "
                f"got {self.headwind!r}"
            )
        w = self.grade_wavelength
        if not (isinstance(w, (int, float)) and math.isfinite(w) and w > 0):
            raise UserInputError(f"HFMConfig.grade_wavelength must be > 0 m, got {w!r}")

    @property
    def flat(self) -> bool:
        """No grade anywhere."""
        return self.grade_pct == 0.0 and self.grade_amp_pct == 0.0

    def grade(self, s: float) -> float:
        """The grade at road position ``s`` [m] as an angle [rad]."""
        pct = self.grade_pct + self.grade_amp_pct * math.sin(
            2.0 * math.pi * s / self.grade_wavelength
        )
        return math.atan(pct / 100.0)

    def grade_force(self, s: float, p: PriusParams) -> float:
        """The grade's road force beyond flat rolling resistance at ``s`` [N].

        m g sin(theta) climbing, plus the rolling resistance's change crr m g (cos(theta) - 1).
        """
        theta = self.grade(s)
        mg = p.mass * p.gravity
        return mg * math.sin(theta) + p.crr * mg * (math.cos(theta) - 1.0)


MAX_GRADE_PCT = 30.0  # [%]
MAX_WIND = 40.0  # [m/s]
_ROAD_FIELDS = tuple(f.name for f in fields(RoadLoad))


def _road_field(name: str, help_text: str, unit: str) -> Any:
    """A field of :class:`HFMConfig` defaulting to :class:`RoadLoad`'s flat road."""
    return field(default=getattr(RoadLoad, name), metadata={"help": help_text, "unit": unit})


@dataclass(frozen=True)
class HFMConfig:
    """The HFM plant as a user sets it: the delay and the Prius figures worth varying.

    The figures default to :class:`PriusParams` (docs/prius.md section 2, with sources); the
    others stay at their defaults. Checked as a whole by building the :class:`PriusParams`.
    """

    delay: float = field(
        default=DEFAULT_DELAY,
        metadata={"help": "actuation delay, a multiple of 10 ms", "unit": "s"},
    )
    mass: float = _prius_field("mass", "test mass", "kg")
    cd: float = _prius_field("cd", "drag coefficient", "-")
    frontal_area: float = _prius_field("frontal_area", "frontal area", "m^2")
    crr: float = _prius_field("crr", "rolling resistance coefficient", "-")
    soc0: float = _prius_field("soc0", "initial battery state of charge", "-")
    battery_discharge_max: float = _prius_field(
        "battery_discharge_max", "battery discharge power limit", "W"
    )
    llc_kp: float = _prius_field("llc_kp", "low-level controller proportional gain", "-")
    llc_ki: float = _prius_field("llc_ki", "low-level controller integral gain", "1/s")
    grade_pct: float = _road_field("grade_pct", "road grade (> 0 uphill)", "percent")
    grade_amp_pct: float = _road_field("grade_amp_pct", "amplitude of the grade's hills", "percent")
    grade_wavelength: float = _road_field("grade_wavelength", "length of one hill", "m")
    headwind: float = _road_field("headwind", "headwind (< 0: tailwind)", "m/s")

    def __post_init__(self) -> None:
        check_delay(self.delay)
        self.prius()  # the figures checked together (SOC window, positivity, ...)
        self.road()

    def prius(self) -> PriusParams:
        """The full :class:`PriusParams` with this config's figures."""
        skip = ("delay", *_ROAD_FIELDS)
        values = {f.name: getattr(self, f.name) for f in fields(self) if f.name not in skip}
        return dataclasses.replace(PriusParams(), **values)

    def road(self) -> RoadLoad:
        """The road grade and headwind of this config."""
        return RoadLoad(**{name: getattr(self, name) for name in _ROAD_FIELDS})

    def check(self, params: ACCParams) -> None:
        """The delay is within the episode and the control step a multiple of 10 ms."""
        check_delay_bound(self.delay, params)
        if not is_multiple(params.dt, MODEL_DT):
            raise UserInputError(
                f"ACCParams.dt ({params.dt} s) must be a multiple of the HFM model step "
                f"{MODEL_DT} s"
            )


def build(params: ACCParams, config: HFMConfig) -> PriusPlant:
    """The HFM plant of ``config``."""
    from sumo_acc.plants.prius.plant import PriusPlant

    return PriusPlant(params, prius=config.prius(), delay=config.delay, road=config.road())


__all__ = [
    "DEFAULT_DELAY",
    "MODEL_DT",
    "RPM",
    "HFMConfig",
    "PriusParams",
    "RoadLoad",
    "build",
    "check_delay",
]
