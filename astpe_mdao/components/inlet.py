"""OpenMDAO components of the UCDA multi-ramp inlet (physics in :mod:`astpe_mdao.vehicle.inlet`).

``InletGeometryComp`` sizes the shock-on-lip geometry at the design Mach number;
``InletFlowComp`` evaluates spillage, the cowl-plane state and the isolator-entrance state at the
flight condition. ``Inlet`` groups the two. Partials are complex step (DESIGN.md section 4).
"""

import numpy as np
import openmdao.api as om

from astpe_mdao.components.sem_base import declare_sem_options
from astpe_mdao.vehicle.inlet import R_AIR, InletGeometry, inlet_flow, inlet_geometry


class InletGeometryComp(om.ExplicitComponent):
    """Shock-on-lip geometry of a planar multi-ramp inlet (design Mach number, alpha = 0)."""

    def initialize(self):
        declare_sem_options(self.options, "n_ramps", "gamma", n_ramps=3)

    def setup(self):
        n = self.options["n_ramps"]
        self.add_input(
            "design_mach",
            7.0,
            units="unitless",
            desc="Mach number of the shock-on-lip design point",
        )
        self.add_input(
            "ramp_angles",
            np.full(n, np.radians(5.0)),
            units="rad",
            desc="flow turning of each compression ramp",
        )
        self.add_input(
            "capture_height",
            0.25,
            units="m",
            desc="cowl-lip height above the first ramp leading edge",
        )
        self.add_output(
            "corner_x",
            np.zeros(n),
            units="m",
            desc="axial position of each ramp's start ([0] is the leading edge)",
        )
        self.add_output(
            "corner_y",
            np.zeros(n),
            units="m",
            desc="height of each ramp's start above the leading edge",
        )
        self.add_output("x_lip", 1.0, units="m", desc="axial position of the cowl lip")
        self.add_output("y_lip", 0.25, units="m", desc="height of the cowl lip")
        self.add_output(
            "x_shoulder",
            1.0,
            units="m",
            desc="axial position where the cowl shock meets the last ramp",
        )
        self.add_output("y_shoulder", 0.1, units="m", desc="height of the ramp shoulder")
        self.add_output("throat_height", 0.1, units="m", desc="isolator-entrance height")
        self.add_output("ramp_lengths", np.ones(n), units="m", desc="surface length of each ramp")
        # The lip height is the capture height itself; everything else depends on all inputs.
        others = [
            "corner_x",
            "corner_y",
            "x_lip",
            "x_shoulder",
            "y_shoulder",
            "throat_height",
            "ramp_lengths",
        ]
        self.declare_partials(others, "*", method="cs")
        self.declare_partials("y_lip", "capture_height", val=1.0)

    def compute(self, inputs, outputs):
        g = inlet_geometry(
            inputs["design_mach"][0],
            inputs["ramp_angles"],
            inputs["capture_height"][0],
            gamma=self.options["gamma"],
        )
        outputs["corner_x"] = g.corner_x
        outputs["corner_y"] = g.corner_y
        outputs["x_lip"] = g.x_lip
        outputs["y_lip"] = g.y_lip
        outputs["x_shoulder"] = g.x_shoulder
        outputs["y_shoulder"] = g.y_shoulder
        outputs["throat_height"] = g.throat_height
        outputs["ramp_lengths"] = g.ramp_lengths


#: Outputs of InletFlowComp: (name, InletFlow attribute, units, desc).
_FLOW_OUTPUTS = (
    ("mass_capture", "mass_capture", "unitless", "captured mass flow over rho V A_capture"),
    ("mdot_capture", "mdot", "kg/s", "captured mass flow (over the capture width)"),
    ("M_cowl", "mach", "unitless", "cowl-plane (stream-thrust averaged) Mach number"),
    ("p_cowl", "p", "Pa", "cowl-plane static pressure"),
    ("T_cowl", "T", "K", "cowl-plane static temperature"),
    ("p0_recovery", "p0_recovery", "unitless", "cowl-plane over freestream total pressure"),
    ("ke_efficiency", "ke_efficiency", "unitless", "kinetic-energy efficiency at the cowl plane"),
    ("M_throat", "mach_throat", "unitless", "isolator-entrance Mach number"),
    ("p_throat", "p_throat", "Pa", "isolator-entrance static pressure"),
    ("T_throat", "T_throat", "K", "isolator-entrance static temperature"),
    (
        "p0_recovery_throat",
        "p0_recovery_throat",
        "unitless",
        "isolator-entrance over freestream total pressure",
    ),
    (
        "ke_efficiency_throat",
        "ke_efficiency_throat",
        "unitless",
        "kinetic-energy efficiency at the isolator entrance",
    ),
    (
        "internal_contraction",
        "internal_contraction",
        "unitless",
        "cowl-plane height over isolator-entrance height",
    ),
    (
        "kantrowitz_margin",
        "kantrowitz_margin",
        "unitless",
        "Kantrowitz contraction limit over internal contraction, minus 1 (>= 0 self-starts)",
    ),
    ("ramp_mach", "ramp_mach", "unitless", "Mach number behind each ramp shock"),
    (
        "ramp_p_ratio",
        "ramp_p_ratio",
        "unitless",
        "static pressure behind each ramp shock over freestream",
    ),
)


_EXTRA_WRT = {
    "mdot_capture": ["p_inf", "T_inf", "width"],
    "p_cowl": ["p_inf"],
    "p_throat": ["p_inf"],
    "T_cowl": ["T_inf"],
    "T_throat": ["T_inf"],
    "internal_contraction": ["throat_height"],
    "kantrowitz_margin": ["throat_height"],
}


class InletFlowComp(om.ExplicitComponent):
    """Off-design inlet flow: mass capture, cowl-plane and isolator-entrance states."""

    def initialize(self):
        declare_sem_options(self.options, "n_ramps", "gamma", n_ramps=3)
        self.options.declare("R", types=float, default=R_AIR, desc="gas constant, J/(kg K)")

    def setup(self):
        n = self.options["n_ramps"]
        self.add_input("mach", 7.0, units="unitless", desc="freestream Mach number")
        self.add_input("alpha", 0.0, units="rad", desc="angle of attack (nose up)")
        self.add_input("p_inf", 1.0e3, units="Pa", desc="freestream static pressure")
        self.add_input("T_inf", 220.0, units="K", desc="freestream static temperature")
        self.add_input("width", 1.0, units="m", desc="inlet capture width (span)")
        self.add_input(
            "ramp_angles",
            np.full(n, np.radians(5.0)),
            units="rad",
            desc="flow turning of each compression ramp",
        )
        self.add_input("corner_x", np.zeros(n), units="m", desc="axial position of each ramp")
        self.add_input("corner_y", np.zeros(n), units="m", desc="height of each ramp's start")
        self.add_input("x_lip", 1.0, units="m", desc="axial position of the cowl lip")
        self.add_input("y_lip", 0.25, units="m", desc="height of the cowl lip")
        self.add_input("throat_height", 0.02, units="m", desc="isolator-entrance height")
        for name, _, units, desc in _FLOW_OUTPUTS:
            shape = n if name.startswith("ramp_") else 1
            self.add_output(name, np.ones(shape), units=units, desc=desc)
        # Declared dependencies: the flow state in freestream ratios depends on the flight condition
        # and the geometry only; dimensional outputs add p_inf and/or T_inf.
        flow = ["mach", "alpha", "ramp_angles", "corner_x", "corner_y", "x_lip", "y_lip"]
        for name, *_ in _FLOW_OUTPUTS:
            wrt = flow + _EXTRA_WRT.get(name, [])
            if name.startswith("ramp_"):
                wrt = ["mach", "alpha", "ramp_angles"]
            elif name == "internal_contraction":
                wrt = flow[2:] + ["throat_height"]
            self.declare_partials(name, wrt, method="cs")

    def compute(self, inputs, outputs):
        g = InletGeometry(
            corner_x=inputs["corner_x"],
            corner_y=inputs["corner_y"],
            x_lip=inputs["x_lip"][0],
            y_lip=inputs["y_lip"][0],
            x_shoulder=None,
            y_shoulder=None,
            throat_height=inputs["throat_height"][0],
            ramp_lengths=None,
        )
        f = inlet_flow(
            inputs["mach"][0],
            inputs["alpha"][0],
            inputs["p_inf"][0],
            inputs["T_inf"][0],
            inputs["ramp_angles"],
            g,
            gamma=self.options["gamma"],
            R=self.options["R"],
        )
        for name, attr, _, _ in _FLOW_OUTPUTS:
            outputs[name] = getattr(f, attr)
        outputs["mdot_capture"] = f.mdot * inputs["width"][0]


class Inlet(om.Group):
    """The UCDA inlet: shock-on-lip geometry, then the flow at the flight condition."""

    def initialize(self):
        declare_sem_options(self.options, "n_ramps", "gamma", n_ramps=3)

    def setup(self):
        n, g = self.options["n_ramps"], self.options["gamma"]
        self.add_subsystem("geometry", InletGeometryComp(n_ramps=n, gamma=g), promotes=["*"])
        self.add_subsystem("flow", InletFlowComp(n_ramps=n, gamma=g), promotes=["*"])
