"""The ASTPE model groups (DESIGN.md section 3): disciplines wired with promoted SI names.

Each study builds the part of the ASTPE workflow it needs. The study inputs live in one
``IndepVarComp`` named ``design`` so that drivers, recorders and the summary see them as outputs
with units; the disciplines follow in data-flow order.
"""

import numpy as np
import openmdao.api as om

from astpe_mdao.components.atmosphere import Atmosphere
from astpe_mdao.components.inlet import Inlet
from astpe_mdao.components.ucda import UCDA
from astpe_mdao.vehicle.geometry import BOUNDS, SEMParams


def _add_atmosphere(group, case):
    """The freestream at the case's altitude, promoted under the DESIGN.md names."""
    group.add_subsystem(
        "atmosphere",
        Atmosphere(num_nodes=1, **case.atmosphere_options()),
        promotes_inputs=["altitude"],
        promotes_outputs=["p_inf", "T_inf", "rho_inf", "a_inf", "mu_inf"],
    )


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
        _add_atmosphere(self, case)
        self.add_subsystem("inlet", Inlet(n_ramps=n, gamma=float(inl.gamma)), promotes=["*"])


class SEMAeroStudy(om.Group):
    """Atmosphere -> UCDA geometry and external aerodynamics of the SEM (study ``sem_aero``)."""

    def initialize(self):
        self.options.declare("case", desc="validated astpe_mdao.case.Case", recordable=False)

    def _extra_design(self, design):
        """Study inputs beyond the flight condition and the geometry (none here)."""

    def _ucda_options(self):
        """Options of the UCDA group beyond the airframe's (none: power off)."""
        return {}

    def setup(self):
        from astpe_mdao.case import sem_params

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
        for name in SEMParams.names():
            _, _, units, desc = BOUNDS[name]
            design.add_output(name, getattr(params, name), units=units, desc=desc)
        if aero.moment_reference is not None:
            design.add_output(
                "x_mrp", aero.moment_reference, units="m", desc="moment reference point"
            )
        self.add_subsystem("design", design, promotes=["*"])
        _add_atmosphere(self, case)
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


class SEMStudy(SEMAeroStudy):
    """Atmosphere -> the whole UCDA of the power-on SEM: geometry, external aero, inlet,
    isolator/combustor, nozzle with the flap and the force assembly (study ``sem``)."""

    def initialize(self):
        super().initialize()
        self.options.declare("hybrid", types=bool, default=False,
                             desc="the paper's hybrid FD/cs combustor partials")

    def _extra_design(self, design):
        from astpe_mdao.case import INPUTS

        case = self.options["case"]
        sj = case.vehicle.scramjet
        design.add_output("phi", case.flight.phi, units="unitless",
                          desc=INPUTS["sem"]["phi"][1].doc)
        for name in ("injector_station", "mixing_length"):
            design.add_output(name, getattr(sj, name), units="m", desc=INPUTS["sem"][name][1].doc)
        design.add_output("mixing_efficiency", sj.mixing_efficiency, units="unitless",
                          desc=INPUTS["sem"]["mixing_efficiency"][1].doc)
        design.add_output("fuel_T", sj.fuel_temperature, units="K",
                          desc="fuel static temperature at injection")
        design.add_output("fuel_speed", sj.fuel_speed, units="m/s", desc="fuel injection speed")
        design.add_output("injection_angle", sj.injection_angle, units="rad",
                          desc="fuel injection angle to the axis")

    def _ucda_options(self):
        from astpe_mdao.case import scramjet_spec

        case = self.options["case"]
        sj = case.vehicle.scramjet
        return {
            "combustor_spec": scramjet_spec(case.data["vehicle"]),
            "n_chars": case.analysis.nozzle_characteristics,
            "rtol": sj.rtol,
            "n_out": sj.n_out,
            "hybrid": self.options["hybrid"],
        }


class BeamStudy(om.Group):
    """Atmosphere -> SEM geometry and the external-aero line load of each load case -> SMB:
    the free-free beam sized by stress ratio, its modes and generalised masses (study
    ``beam``)."""

    def initialize(self):
        self.options.declare("case", desc="validated astpe_mdao.case.Case", recordable=False)

    def setup(self):
        from astpe_mdao.case import sem_params
        from astpe_mdao.components.smb import SMB
        from astpe_mdao.components.ucda import ExternalAeroComp, SEMGeometryComp

        case = self.options["case"]
        params = sem_params(case.data["vehicle"])
        aero = case.vehicle.aero
        st = case.vehicle.structure
        n_ramps = len(params.ramp_angles)
        common = {"n_ramps": n_ramps, "n_nodes": aero.structural_nodes,
                  "gamma": float(case.vehicle.engine.gamma)}
        design = om.IndepVarComp()
        design.add_output("mach", case.flight.mach, units="unitless", desc="freestream Mach number")
        design.add_output("altitude", case.flight.altitude, units="m", desc="geometric altitude")
        for k, a in enumerate(st.load_alpha):
            design.add_output(f"alpha_{k}", a, units="rad", desc=f"angle of attack, load case {k}")
        design.add_output("delta", 0.0, units="rad",
                          desc="control deflection of the load cases (undeflected)")
        design.add_output("tps_areal_mass", st.tps_areal_mass, units="kg/m**2",
                          desc="TPS mass per wetted area")
        if st.item_mass:
            design.add_output("item_mass", np.asarray(st.item_mass, dtype=float), units="kg",
                              desc="mass of each non-structural item")
        for name in SEMParams.names():
            _, _, units, desc = BOUNDS[name]
            design.add_output(name, getattr(params, name), units=units, desc=desc)
        self.add_subsystem("design", design, promotes=["*"])
        _add_atmosphere(self, case)
        self.add_subsystem("geometry", SEMGeometryComp(**common), promotes=["*"])
        for k in range(len(st.load_alpha)):
            self.add_subsystem(
                f"aero_{k}",
                ExternalAeroComp(**common, T_wall=float(aero.wall_temperature),
                                 transition=float(aero.transition_re_theta)),
                promotes_inputs=[("alpha", f"alpha_{k}"), ("x_mrp", "x_centroid"), "*"],
                promotes_outputs=[("line_load", f"line_load_{k}")],
            )
        items = []
        if st.item_mass:
            x1 = st.item_x1 if st.item_x1 is not None else st.item_x0
            names = st.item_names or [f"item {i}" for i in range(len(st.item_mass))]
            items = [{"name": nm, "mass": m, "x0": a, "x1": b}
                     for nm, m, a, b in zip(names, st.item_mass, st.item_x0, x1, strict=True)]
        n = aero.structural_nodes
        self.add_subsystem(
            "tps_mass",
            om.ExecComp("m_tps = tps_areal_mass * section_perimeter",
                        m_tps={"shape": n, "units": "kg/m",
                               "desc": "TPS mass per length (until TPSOPT sizes it)"},
                        tps_areal_mass={"val": st.tps_areal_mass, "units": "kg/m**2",
                                        "desc": "TPS mass per wetted area"},
                        section_perimeter={"shape": n, "units": "m",
                                           "desc": "cross-section perimeter at the nodes"},
                        has_diag_partials=True),
            promotes=["*"],
        )
        self.add_subsystem(
            "smb",
            SMB(n_nodes=n, n_modes=st.n_modes, n_cases=len(st.load_alpha),
                material=st.material, safety_factor=st.safety_factor, min_gauge=st.min_gauge,
                timoshenko=st.timoshenko, items=items),
            promotes=["*"],
        )


def tps_problem(case):
    """The :class:`~astpe_mdao.thermal.sizing.TPSProblem` of a study-``tps`` case: two heat-flux
    points per patch (at a quarter and three quarters of it), their cold-wall heat-flux history
    along the trajectory by the tangent-wedge surface flow and Eckert acreage heating
    (:func:`astpe_mdao.thermal.heating.heat_flux_history`), interpolated onto the conduction's
    uniform time grid."""
    from astpe_mdao.thermal.heating import WedgeConeSurface, heat_flux_history
    from astpe_mdao.thermal.sizing import Patch, TPSProblem

    c, tr = case.vehicle.tps, case.trajectory
    s = np.array([0.25, 0.75])
    patches = [Patch(n, a, b, ar, s=s) for n, a, b, ar in
               zip(c.patch_names, c.patch_x0, c.patch_x1, c.patch_area, strict=True)]
    x = np.concatenate([p.x0 + s * (p.x1 - p.x0) for p in patches])
    incl = np.repeat(np.asarray(c.patch_inclination, dtype=float), s.size)
    traj = {"time": np.asarray(tr.time), "mach": np.asarray(tr.mach),
            "altitude": np.asarray(tr.altitude), "alpha": np.asarray(tr.alpha)}
    hist = heat_flux_history(traj, WedgeConeSurface(np.maximum(x, 1e-3), incl),
                             c.wall_temperature)
    t = np.linspace(tr.time[0], tr.time[-1], tr.steps + 1)
    q = np.stack([np.interp(t, traj["time"], np.real(hist.q[:, i])) for i in range(x.size)],
                 axis=1)
    back = (("sink", c.sink_areal_heat_capacity) if c.sink_areal_heat_capacity > 0.0
            else "adiabatic")
    h0 = None
    if c.hot_wall:
        from astpe_mdao.atmosphere.us76 import us76
        from astpe_mdao.thermal.heating import CP_AIR

        atm = [us76(float(z)) for z in traj["altitude"]]
        h0_traj = np.array([CP_AIR * a.T + 0.5 * (m * a.a) ** 2
                            for a, m in zip(atm, traj["mach"], strict=True)])
        h0 = np.interp(t, traj["time"], h0_traj)
    return TPSProblem(patches, t, np.maximum(q, 0.0), concept_name=c.concept,
                      sized=c.sized_layer, T0=c.initial_temperature, emissivity=c.emissivity,
                      back=back, properties=c.properties, h0=h0)


class TPSStudy(om.Group):
    """TPSOPT on its own (study ``tps``): the heat pulse of every patch along the case's
    trajectory and the insulation sized to the bondline limit."""

    def initialize(self):
        self.options.declare("case", desc="validated astpe_mdao.case.Case", recordable=False)

    def setup(self):
        from astpe_mdao.components.tpsopt import TPSOPT

        case = self.options["case"]
        pr = tps_problem(case)
        P = len(pr.patches)
        x_end = max(case.vehicle.tps.patch_x1)
        design = om.IndepVarComp()
        design.add_output("q_scale", np.ones(P), units="unitless",
                          desc="scale of each patch's heat-flux history")
        design.add_output("x_nodes", np.linspace(0.0, x_end, 21), units="m",
                          desc="stations of the TPS mass distribution")
        self.add_subsystem("design", design, promotes=["*"])
        self.add_subsystem("tpsopt", TPSOPT(problem=pr, n_nodes=21), promotes=["*"])
        self.problem_ = pr


class CombustorStudy(om.Group):
    """The UCDA scramjet combustor alone at a given entry state (study ``combustor``)."""

    def initialize(self):
        self.options.declare("case", desc="validated astpe_mdao.case.Case", recordable=False)

    def setup(self):
        from astpe_mdao.case import INPUTS, combustor_spec
        from astpe_mdao.components.combustor import SPEC_INPUTS, Combustor

        case = self.options["case"]
        c = case.vehicle.combustor
        spec = combustor_spec(case.data["vehicle"])
        design = om.IndepVarComp()
        units = {"p_in": "Pa", "T_in": "K", "mixing_length": "m"}
        units.update({k: u for k, (u, _) in SPEC_INPUTS.items()})
        comb = Combustor(spec=spec, n_out=c.n_out, rtol=c.rtol)
        for name, (key, field) in INPUTS["combustor"].items():
            if name in SPEC_INPUTS and not comb.has_spec_input(name):
                continue  # e.g. the lengths of a combustor with an area profile
            value = getattr(c, key.rsplit(".", 1)[1])
            design.add_output(name, value, units=units.get(name, "unitless"), desc=field.doc)
        self.add_subsystem("design", design, promotes=["*"])
        self.add_subsystem("combustor", comb, promotes=["*"])


def build_model(case, hybrid=False):
    """The model group for ``case.study`` (``hybrid``: study sem's hybrid FD/cs combustor)."""
    if case.study == "inlet":
        return InletStudy(case=case)
    if case.study == "sem_aero":
        return SEMAeroStudy(case=case)
    if case.study == "combustor":
        return CombustorStudy(case=case)
    if case.study == "sem":
        return SEMStudy(case=case, hybrid=hybrid)
    if case.study == "beam":
        return BeamStudy(case=case)
    if case.study == "tps":
        return TPSStudy(case=case)
    raise ValueError(f"unknown study {case.study!r}")  # unreachable: the case loader checks it
