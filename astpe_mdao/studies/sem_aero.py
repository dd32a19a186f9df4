"""Study ``sem_aero``: the single-engine missile's airframe, power off.

Schema ``[vehicle.forebody]``, ``.engine``, ``.upper``, ``.control``, ``.aero`` (shared with the
studies ``sem`` and ``beam``); model atmosphere -> UCDA geometry and external aerodynamics; plots:
the planform and the Figure 8-style keel-line surface pressures.
"""

import numpy as np
import openmdao.api as om

from astpe_mdao.components.ucda import UCDA
from astpe_mdao.errors import AstpeAnalysisError
from astpe_mdao.schema import REQUIRED, Field, quantity
from astpe_mdao.studies.base import Study, add_atmosphere, case_option, flight_inputs, register
from astpe_mdao.vehicle.geometry import BOUNDS, SEMParams, build_geometry

#: SEM (study sem_aero) case keys: section -> key -> (SEMParams field, default, shown units).
#: Bounds and meanings come from astpe_mdao.vehicle.geometry.BOUNDS (one source of truth).
SEM_KEYS = {
    "forebody": {
        "length": ("forebody_length", REQUIRED, None),
        "span": ("span", REQUIRED, None),
        "inner_span": ("inner_span", REQUIRED, None),
        "planform_exponent": ("planform_exponent", 0.5, None),
        "wedge_exponent": ("wedge_exponent", 0.5, None),
        "wedge_angle": ("wedge_angle", REQUIRED, "deg"),
    },
    "engine": {
        "design_mach": ("design_mach", REQUIRED, None),
        "ramp_angles": ("ramp_angles", REQUIRED, "deg"),
        "isolator_length": ("isolator_length", REQUIRED, None),
        "combustor_constant_length": ("combustor_constant_length", REQUIRED, None),
        "combustor_expanding_length": ("combustor_expanding_length", REQUIRED, None),
        "combustor_area_ratio": ("combustor_area_ratio", REQUIRED, None),
        "nozzle_length": ("nozzle_length", REQUIRED, None),
        "nozzle_ramp_angle": ("nozzle_ramp_angle", REQUIRED, "deg"),
        "cowl_extension": ("cowl_extension", 0.0, None),
        "cowl_thickness": ("cowl_thickness", 0.01, None),
    },
    "upper": {
        "height": ("upper_height", REQUIRED, None),
        "nose_exponent": ("upper_nose_exponent", 2.0, None),
        "boattail_start": ("boattail_start", REQUIRED, None),
        "base_height": ("base_height", REQUIRED, None),
    },
    "control": {
        "chord": ("flap_chord", REQUIRED, None),
        "span": ("flap_span", REQUIRED, None),
    },
}

def _airframe_sections():
    """The SEM airframe sections: [vehicle.forebody], .engine, .upper, .control, .aero."""
    out = {}
    for sec, keys in SEM_KEYS.items():
        out[sec] = {}
        for key, (name, default, shown) in keys.items():
            lo, hi, units, desc = BOUNDS[name]
            units = "" if units == "unitless" else units
            doc = desc[0].upper() + desc[1:] + "."
            arr = {"array": True, "max_len": 6} if name == "ramp_angles" else {}
            out[sec][key] = quantity(doc, units, default, lo, hi, shown=shown, **arr)
    out["engine"]["gamma"] = Field(
        "float", "Ratio of specific heats of the air.", 1.4, lo=1.0, hi=1.67, lo_open=True
    )
    out["aero"] = {
        "wall_temperature": quantity(
            "Wall temperature for skin friction and heating.", "K", 300.0, 100.0, 4000.0
        ),
        "transition_re_theta": Field(
            "float",
            "Transition criterion Re_theta / M_e (laminar below, turbulent above).",
            250.0,
            lo=1.0,
            hi=1.0e5,
        ),
        "structural_nodes": Field(
            "int", "Structural nodes (line loads, section properties).", 21, lo=3, hi=201
        ),
        "moment_reference": quantity(
            "Moment reference point x (from the nose); default: the volume centroid.",
            "m",
            None,
            0.0,
            1000.0,
        ),
    }
    return out


#: The airframe sections (one dict each, shared by every SEM study).
AIRFRAME_SECTIONS = _airframe_sections()


def sem_params(vehicle):
    """:class:`~astpe_mdao.vehicle.geometry.SEMParams` from a validated ``vehicle`` dict."""
    kw = {}
    for sec, keys in SEM_KEYS.items():
        for key, (name, _, _) in keys.items():
            v = vehicle[sec][key]
            kw[name] = np.array(v, dtype=float) if isinstance(v, list) else v
    return SEMParams(**kw)


def sem_key(name):
    """The case key of the SEMParams field ``name`` (``vehicle`` if it is none)."""
    for sec, keys in SEM_KEYS.items():
        for key, (field_name, _, _) in keys.items():
            if field_name == name:
                return f"vehicle.{sec}.{key}"
    return "vehicle"


#: Study inputs of the airframe: the flight condition and every geometry design variable.
AIRFRAME_INPUTS = {
    **flight_inputs("mach", "altitude", "alpha", "delta"),
    **{
        name: (f"vehicle.{sec}.{key}", AIRFRAME_SECTIONS[sec][key])
        for sec, keys in SEM_KEYS.items()
        for key, (name, _, _) in keys.items()
    },
}


def check_airframe(ld, data):
    """The SEM geometry must build: no self-intersection, feasible shock-on-lip ramps."""
    try:
        build_geometry(sem_params(data["vehicle"]), gamma=data["vehicle"]["engine"]["gamma"])
    except ValueError as exc:
        name = str(exc).split(" ", 1)[0]
        raise ld.err(sem_key(name), None, f"geometry: {exc}") from None
    except AstpeAnalysisError as exc:
        raise ld.err("vehicle", None, f"infeasible SEM geometry: {exc.reason}") from None


def add_airframe_design(design, params):
    """The geometry design variables as outputs of the ``design`` IndepVarComp."""
    for name in SEMParams.names():
        _, _, units, desc = BOUNDS[name]
        design.add_output(name, getattr(params, name), units=units, desc=desc)


class SEMAeroGroup(om.Group):
    """Atmosphere -> UCDA geometry and external aerodynamics of the SEM (study ``sem_aero``)."""

    def initialize(self):
        case_option(self)

    def _extra_design(self, design):
        """Study inputs beyond the flight condition and the geometry (none here)."""

    def _ucda_options(self):
        """Options of the UCDA group beyond the airframe's (none: power off)."""
        return {}

    def setup(self):
        case = self.options["case"]
        params = sem_params(case.data["vehicle"])
        aero = case.vehicle.aero
        design = om.IndepVarComp()
        design.add_output("mach", case.flight.mach, units="unitless", desc="freestream Mach number")
        design.add_output("altitude", case.flight.altitude, units="m", desc="geometric altitude")
        design.add_output("alpha", case.flight.alpha, units="rad", desc="angle of attack")
        design.add_output(
            "delta", case.flight.delta, units="rad", desc="control deflection (trailing edge down)"
        )
        self._extra_design(design)
        add_airframe_design(design, params)
        if aero.moment_reference is not None:
            design.add_output(
                "x_mrp", aero.moment_reference, units="m", desc="moment reference point"
            )
        self.add_subsystem("design", design, promotes=["*"])
        add_atmosphere(self, case)
        self.add_subsystem(
            "ucda",
            UCDA(
                n_ramps=len(params.ramp_angles),
                n_nodes=aero.structural_nodes,
                gamma=float(case.vehicle.engine.gamma),
                T_wall=float(aero.wall_temperature),
                transition=float(aero.transition_re_theta),
                **self._ucda_options(),
            ),
            promotes=["*"],
        )
        if aero.moment_reference is None:
            self.connect("x_centroid", "x_mrp")


@register
class SEMAeroStudy(Study):
    """The SEM airframe, power off: forces, moments, coefficients, control increments."""

    name = "sem_aero"
    order = 20
    example_case = "sem_aero.toml"
    summary = "the SEM airframe's external aerodynamics, power off"
    vehicle_sections = AIRFRAME_SECTIONS
    inputs = AIRFRAME_INPUTS
    outputs = {
        "F_x": ("N", "body-axis force, forward"),
        "F_z": ("N", "body-axis force, down"),
        "M_y": ("N*m", "pitching moment, nose up, about the moment reference point"),
        "lift": ("N", "lift"),
        "drag": ("N", "drag"),
        "C_L": ("", "lift coefficient on the planform area"),
        "C_D": ("", "drag coefficient on the planform area"),
        "C_M": ("", "pitching-moment coefficient (planform area, body length)"),
        "L_over_D": ("", "lift-to-drag ratio"),
        "hinge_moment": ("N*m", "control-surface hinge moment, trailing edge up"),
        "dF_z": ("N", "body-axis normal-force increment of the control deflection"),
        "dM_y": ("N*m", "pitching-moment increment of the control deflection"),
        "volume": ("m**3", "vehicle volume"),
        "wetted_area": ("m**2", "wetted area"),
        "planform_area": ("m**2", "planform (reference) area"),
        "capture_height": ("m", "inlet capture height"),
        "length": ("m", "vehicle length"),
    }

    def check(self, ld, data):
        check_airframe(ld, data)

    #: The case -> physics translation, for the plots (``case.definition.sem_params``).
    sem_params = staticmethod(sem_params)

    def build_group(self, case, hybrid=False):
        return SEMAeroGroup(case=case)

    def plots(self, case, values, extra, plots_dir):
        """The planform and the surface pressures (none where the flight point failed)."""
        from astpe_mdao.post.sem_plots import sem_planform, surface_pressure

        p = plots_dir / "sem_planform.png"
        sem_planform(case, values, p)
        written = [p]
        p = plots_dir / "surface_pressure.png"
        try:
            surface_pressure(case, values, p)
            written.append(p)
        except AstpeAnalysisError:
            pass  # the flight point itself failed; its reason is in the summary
        return written
