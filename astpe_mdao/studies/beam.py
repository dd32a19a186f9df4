"""Study ``beam``: SMB, the free-free beam of the SEM airframe under its load cases.

Schema: the airframe sections of study ``sem_aero`` and ``[vehicle.structure]``; model
atmosphere -> SEM geometry and the external-aero line load of each load case -> SMB (stress-ratio
sizing, free-free modes, generalised masses); plots: Figures 21-23.
"""

import numpy as np
import openmdao.api as om

from astpe_mdao.components.smb import SMB
from astpe_mdao.components.ucda import ExternalAeroComp, SEMGeometryComp
from astpe_mdao.schema import DEG, Field, quantity
from astpe_mdao.studies.base import Study, add_atmosphere, case_option, register
from astpe_mdao.studies.sem_aero import (
    AIRFRAME_INPUTS,
    AIRFRAME_SECTIONS,
    add_airframe_design,
    check_airframe,
    sem_params,
)


def _structure_section():
    """[vehicle.structure]: material, sizing, modes, mass items and load cases."""
    q = quantity
    return {
        "material": Field("str", "Skin material (astpe_mdao.structure.materials: aluminium "
                          "2024-T3, 2219-T87, Ti-6Al-4V, Inconel 718; names as "
                          "`astpe_mdao.structure.materials.names()`).", "Ti-6Al-4V"),
        "safety_factor": Field("float", "Factor of safety on the allowable stress.", 1.5,
                               lo=1.0, hi=5.0),
        "min_gauge": q("Minimum skin thickness.", "m", 0.5e-3, 0.0, 0.1, lo_open=True,
                       shown="mm"),
        "n_modes": Field("int", "Elastic modes computed.", 6, lo=1, hi=40),
        "timoshenko": Field("bool", "Timoshenko beam (shear deformation and rotary inertia) "
                            "instead of Euler-Bernoulli.", False),
        "tps_areal_mass": q("TPS mass per wetted area, spread over the section perimeter "
                            "(until TPSOPT sizes it).", "kg/m**2", 0.0, 0.0, 1000.0),
        "item_names": Field("str", "Non-structural mass items (systems, payload, engine, "
                            "fuel), one name each; the item_* lists need one value per item.",
                            None, array=True, min_len=0, max_len=64),
        "item_mass": q("Mass of each item.", "kg", None, 0.0, 1.0e7, array=True, min_len=0,
                       max_len=64),
        "item_x0": q("Station of each item from the nose (the start of a distributed item).",
                     "m", None, 0.0, 1000.0, array=True, min_len=0, max_len=64),
        "item_x1": q("End station of a distributed item (equal to item_x0 for a point mass); "
                     "default: point masses.", "m", None, 0.0, 1000.0, array=True, min_len=0,
                     max_len=64),
        "load_alpha": q("Angle of attack of each load case at the case's Mach number and "
                        "altitude: its external-aero line load, balanced by the inertial relief "
                        "of the free beam (heave and pitch accelerations; the load factor "
                        "lift / (m g) is an output).", "rad", [0.0], -30 * DEG, 30 * DEG,
                        shown="deg", array=True, max_len=16),
    }


#: [vehicle.structure] keys -> Field.
STRUCTURE_SECTION = _structure_section()


def check_structure(ld, c):
    """[vehicle.structure]: a known material, item lists of one length, load lists of one."""
    from astpe_mdao.structure.materials import material, material_names

    try:
        material(c["material"])
    except ValueError:
        raise ld.err("vehicle.structure.material", c["material"],
                     f"one of {', '.join(material_names())} (case-insensitive)") from None
    n = None
    for key in ("item_names", "item_mass", "item_x0", "item_x1"):
        if c[key] is None:
            continue
        if n is None:
            n = len(c[key])
        elif len(c[key]) != n:
            raise ld.err(f"vehicle.structure.{key}", c[key],
                         f"one value per item ({n} items from the item_* lists before it)")
    if n and (c["item_mass"] is None or c["item_x0"] is None):
        raise ld.err("vehicle.structure.item_mass", c["item_mass"],
                     "items need item_mass and item_x0")
    if c["item_x1"] is not None:
        for i, (a, b) in enumerate(zip(c["item_x0"], c["item_x1"], strict=True)):
            if b < a:
                raise ld.err(f"vehicle.structure.item_x1[{i}]", b,
                             f">= item_x0[{i}] = {a:g} m")


class BeamGroup(om.Group):
    """Atmosphere -> SEM geometry and the external-aero line load of each load case -> SMB:
    the free-free beam sized by stress ratio, its modes and generalised masses (study
    ``beam``)."""

    def initialize(self):
        case_option(self)

    def setup(self):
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
        add_airframe_design(design, params)
        self.add_subsystem("design", design, promotes=["*"])
        add_atmosphere(self, case)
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


@register
class BeamStudy(Study):
    """SMB on the SEM airframe: sized skin, mass properties and the free-free modes."""

    name = "beam"
    order = 50
    example_case = "beam_sem.toml"
    summary = "SMB: the SEM's free-free beam, sized by stress ratio, and its modes"
    vehicle_sections = {**AIRFRAME_SECTIONS, "structure": STRUCTURE_SECTION}
    inputs = {
        **{k: v for k, v in AIRFRAME_INPUTS.items() if k not in ("delta", "alpha")},
        "tps_areal_mass": ("vehicle.structure.tps_areal_mass",
                           STRUCTURE_SECTION["tps_areal_mass"]),
    }
    outputs = {
            "mass_structure": ("kg", "sized structural (skin) mass"),
            "mass_total": ("kg", "total mass of the beam model"),
            "x_cg": ("m", "centre of gravity from the nose"),
            "I_yy": ("kg*m**2", "pitch inertia about the centre of gravity"),
            "freq_1": ("Hz", "first elastic bending frequency"),
    }

    def check(self, ld, data):
        """The material and the item lists; then the airframe."""
        check_structure(ld, data["vehicle"]["structure"])
        check_airframe(ld, data)

    def build_group(self, case, hybrid=False):
        return BeamGroup(case=case)

    def plots(self, case, values, extra, plots_dir):
        """Figures 21 (thickness, EI, GJ), 22 (frequencies) and 23 (mode shapes)."""
        if not values:
            return []
        from astpe_mdao.post import beam_plots as bp

        return [fun(case, values, plots_dir / name) for name, fun in (
            ("fig21_thickness_EI_GJ.png", bp.distributions),
            ("fig22_frequencies.png", bp.frequencies),
            ("fig23_mode_shapes.png", bp.mode_shapes))]
