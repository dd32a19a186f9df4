"""The ASTPE model groups (DESIGN.md section 3): disciplines wired with promoted SI names.

Each study builds the part of the ASTPE workflow it needs. The study inputs live in one
``IndepVarComp`` named ``design`` so that drivers, recorders and the summary see them as outputs
with units; the disciplines follow in data-flow order.
"""

import numpy as np
import openmdao.api as om

from astpe_mdao.components.atmosphere import Atmosphere
from astpe_mdao.components.inlet import Inlet


class InletStudy(om.Group):
    """Atmosphere -> UCDA inlet at one flight condition (study ``inlet``)."""

    def initialize(self):
        self.options.declare("case", desc="validated astpe_mdao.case.Case", recordable=False)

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
        self.add_subsystem(
            "atmosphere",
            Atmosphere(num_nodes=1, **case.atmosphere_options()),
            promotes_inputs=["altitude"],
            promotes_outputs=["p_inf", "T_inf", "rho_inf", "a_inf", "mu_inf"],
        )
        self.add_subsystem("inlet", Inlet(n_ramps=n, gamma=float(inl.gamma)), promotes=["*"])


def build_model(case):
    """The model group for ``case.study``."""
    if case.study == "inlet":
        return InletStudy(case=case)
    raise ValueError(f"unknown study {case.study!r}")  # unreachable: the case loader checks it
