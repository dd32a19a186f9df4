"""Study ``inlet``: the UCDA ramp inlet alone at one flight condition.

Schema ``[vehicle.inlet]``; model atmosphere -> inlet (shock-on-lip geometry, off-design flow);
plots: the flowpath with its shocks and the off-design map.
"""

import math

import numpy as np
import openmdao.api as om

from astpe_mdao.components.inlet import Inlet
from astpe_mdao.errors import AstpeAnalysisError
from astpe_mdao.schema import DEG, Field, quantity
from astpe_mdao.studies.base import Study, add_atmosphere, case_option, flight_inputs, register

INLET_SECTION = {
    "design_mach": quantity("Mach number of the shock-on-lip design point.", "", lo=1.5, hi=25.0),
    "ramp_angles": quantity("Flow turning of each compression ramp.", "rad", lo=0.0,
                            hi=30 * DEG, shown="deg", lo_open=True, array=True, max_len=6),
    "capture_height": quantity("Lip height above the first ramp's leading edge.", "m", lo=0.0,
                               hi=50.0, lo_open=True),
    "width": quantity("Inlet span (the capture width).", "m", 1.0, 0.0, 50.0, lo_open=True),
    "gamma": Field("float", "Ratio of specific heats of the air.", 1.4, lo=1.0, hi=1.67,
                   lo_open=True),
}


class InletGroup(om.Group):
    """Atmosphere -> UCDA inlet at one flight condition (study ``inlet``)."""

    def initialize(self):
        case_option(self)

    def setup(self):
        case = self.options["case"]
        inl = case.vehicle.inlet
        n = len(inl.ramp_angles)
        design = om.IndepVarComp()
        design.add_output("mach", case.flight.mach, units="unitless", desc="freestream Mach number")
        design.add_output("altitude", case.flight.altitude, units="m", desc="geometric altitude")
        design.add_output("alpha", case.flight.alpha, units="rad", desc="angle of attack")
        design.add_output(
            "design_mach",
            inl.design_mach,
            units="unitless",
            desc="Mach number of the shock-on-lip design point",
        )
        design.add_output(
            "ramp_angles",
            np.asarray(inl.ramp_angles),
            units="rad",
            desc="flow turning of each compression ramp",
        )
        design.add_output(
            "capture_height",
            inl.capture_height,
            units="m",
            desc="cowl-lip height above the first ramp leading edge",
        )
        design.add_output("width", inl.width, units="m", desc="inlet capture width")
        self.add_subsystem("design", design, promotes=["*"])
        add_atmosphere(self, case)
        self.add_subsystem("inlet", Inlet(n_ramps=n, gamma=float(inl.gamma)), promotes=["*"])


@register
class InletStudy(Study):
    """The ramp inlet alone: mass capture, recovery, cowl-plane and isolator-entrance states."""

    name = "inlet"
    order = 10
    example_case = "inlet_mach7.toml"
    summary = "the UCDA ramp inlet alone at one flight condition"
    vehicle_sections = {"inlet": INLET_SECTION}
    inputs = {
        **flight_inputs("mach", "altitude", "alpha"),
        "design_mach": ("vehicle.inlet.design_mach", INLET_SECTION["design_mach"]),
        "ramp_angles": ("vehicle.inlet.ramp_angles", INLET_SECTION["ramp_angles"]),
        "capture_height": ("vehicle.inlet.capture_height", INLET_SECTION["capture_height"]),
    }
    outputs = {
        "mass_capture": ("", "captured mass flow over rho V A_capture"),
        "mdot_capture": ("kg/s", "captured mass flow"),
        "M_cowl": ("", "cowl-plane Mach number"),
        "p_cowl": ("Pa", "cowl-plane static pressure"),
        "T_cowl": ("K", "cowl-plane static temperature"),
        "p0_recovery": ("", "cowl-plane total-pressure recovery"),
        "ke_efficiency": ("", "kinetic-energy efficiency"),
        "M_throat": ("", "isolator-entrance Mach number"),
        "p_throat": ("Pa", "isolator-entrance static pressure"),
        "T_throat": ("K", "isolator-entrance static temperature"),
        "p0_recovery_throat": ("", "isolator-entrance total-pressure recovery"),
        "ke_efficiency_throat": ("", "isolator-entrance kinetic-energy efficiency"),
        "throat_height": ("m", "isolator-entrance height"),
        "internal_contraction": ("", "cowl-plane over isolator-entrance height"),
        "kantrowitz_margin": ("", "Kantrowitz limit over internal contraction, minus 1"),
    }

    def check(self, ld, data):
        """The ramps must admit a shock-on-lip design at the design Mach number."""
        from astpe_mdao.vehicle.inlet import inlet_geometry

        inl = data["vehicle"]["inlet"]
        try:
            inlet_geometry(
                inl["design_mach"], inl["ramp_angles"], inl["capture_height"], inl["gamma"]
            )
        except AstpeAnalysisError as exc:
            raise ld.err(
                "vehicle.inlet.ramp_angles",
                [f"{math.degrees(a):g} deg" for a in inl["ramp_angles"]],
                f"no shock-on-lip design at design_mach = {inl['design_mach']:g}: {exc.reason}",
            ) from None

    def build_group(self, case, hybrid=False):
        return InletGroup(case=case)

    def plots(self, case, values, extra, plots_dir):
        """The flowpath and the off-design map, drawn from the case, so also when the flight
        point failed."""
        from astpe_mdao.post.plots import inlet_flowpath, inlet_off_design

        written = []
        for fname, fun in (("inlet_flowpath.png", inlet_flowpath),
                           ("inlet_off_design.png", inlet_off_design)):
            p = plots_dir / fname
            fun(case, values, p)
            written.append(p)
        return written
