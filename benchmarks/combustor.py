"""Benchmark of the quasi-1-D combustor solve against a Cantera + scipy BDF reference (issue 4).

Run with ``OPENBLAS_NUM_THREADS=1 python benchmarks/combustor.py`` (optionally name the cases:
``h2o2``, ``kundu``). For each mechanism the same problem is solved three ways, one run each:

1. **reference**: the quasi-1-D equations of :mod:`astpe_mdao.propulsion.combustor` (mass,
   momentum, energy, species; velocity equation eq. 11) written out again below with Cantera's
   thermo and rates (``cantera.Solution``: ``partial_molar_enthalpies``, ``cp_mass``,
   ``net_production_rates``), integrated by ``scipy.integrate.solve_ivp(method="BDF")``
   piecewise between the same break stations as :func:`solve_combustor` (entry, duct
   stations, injector, mixing-profile kinks, end of mixing), with the same terminal choking
   event. BDF is run twice: with its own finite-difference Jacobian and with our analytic
   Jacobian (the compiled :func:`~astpe_mdao.propulsion.combustor_kernels.jacobian`); the fastest
   of the four variants (each Jacobian with atol 1e-10 or 1e-3 rtol) at the required accuracy
   is the reference for the speed target. A variant that takes over ``BUDGET`` (60 s) is
   abandoned and reported as failed.
2. **ours, real**: :func:`astpe_mdao.propulsion.combustor.solve_combustor` (RODAS4 Rosenbrock with
   the analytic Jacobian, :mod:`astpe_mdao.numerics.stiff`).
3. **ours, complex step**: the same call with the entry temperature T0 + 1e-30 i; the
   imaginary part of the exit state over 1e-30 is d(exit)/dT0.

Equal accuracy: a truth exit temperature is computed by our solver at rtol 1e-8 (atol 1e-13) and
cross-checked against BDF at rtol 1e-8 (independent implementation, Cantera kinetics). For each
method a tolerance ladder rtol = 1e-2 ... 1e-6 (atol = 1e-10 on all components, our solver's
default; BDF also with atol = 1e-3 rtol) is run; the rungs whose exit T, and the exit T of
every tighter rung, is within 0.1 % of the truth are accurate, and the fastest accurate rung of
each method is the one compared. The complex-step solve uses our real solve's rtol. Wall times are
one run each (no repeats: the machine is shared), after an untimed warm-up of both RHSs.

RHS evaluations: for BDF the count includes the finite-difference Jacobian columns (counted by a
wrapper; scipy's ``nfev`` does not include them); for ours it is the solver's ``n_fev`` (one
batched complex-step call per Jacobian is listed apart, as ``jev``).

Targets (issue 4): ours real >= 5x faster than the reference at equal accuracy; complex step
<= 2.5x ours real; both mechanisms, 1.5 m duct.

The cases (chosen to ignite and burn without choking; see the printed Mach minimum):

* ``h2o2``: Cantera's ``h2o2.yaml`` (10 species, 29 reactions), H2 fuel at 300 K and 1200 m/s
  axial velocity, air 78/21/1 % N2/O2/Ar by volume (issue 4), entry T0 1200 K, p0 1 bar,
  M0 2.5, phi 0.4, area ratio 1.5.
* ``kundu``: the Kundu 1999 Jet-A mechanism ``kundu_jeta.yaml`` (16 species, 23 steps), C12H23
  fuel at 300 K and 300 m/s, air 23.3/76.7 % O2/N2 by mass (the mechanism has no Ar), entry
  T0 1300 K, p0 1 bar, M0 2.5, phi 0.6, area ratio 2.

Both: duct 0.05 m high and 0.1 m wide, constant area 0-0.75 m then linearly expanding to the
exit at 1.5 m; injector at 0.05 m; Rogers mixing profile (:func:`astpe_mdao.propulsion.mixing.
rogers`) over 0.5 m with 90 % mixing efficiency; walls C_f = 0.002 at 1000 K.
"""

import sys
import time
from dataclasses import dataclass

import cantera as ct
import numpy as np
from scipy.integrate import solve_ivp

from astpe_mdao.chemistry.mechanism import _resolve, load_mechanism
from astpe_mdao.propulsion import mixing
from astpe_mdao.propulsion.combustor import (
    R_U,
    Duct,
    MassAddition,
    MixtureGas,
    Walls,
    _CompiledSegment,
    _segments,
    combustor_jacobian,
    rhs,
    solve_combustor,
)

CASES = {
    "h2o2": dict(mech="h2o2.yaml", fuel="H2", o2_per_fuel=0.5, air={"N2": 0.78, "O2": 0.21,
                 "AR": 0.01}, air_basis="mole", T0=1200.0, p0=1.0e5, M0=2.5, phi=0.4,
                 area_ratio=1.5, T_fuel=300.0, u_fuel=1200.0),
    "kundu": dict(mech="kundu_jeta.yaml", fuel="C12H23", o2_per_fuel=17.75,
                  air={"O2": 0.233, "N2": 0.767}, air_basis="mass", T0=1300.0, p0=1.0e5,
                  M0=2.5, phi=0.6, area_ratio=2.0, T_fuel=300.0, u_fuel=300.0),
}
X_END = 1.5
H0, WIDTH = 0.05, 0.1
X_INJ, L_MIX, ETA_MIX = 0.05, 0.5, 0.9
WALLS = Walls(cf=0.002, T_wall=1000.0)
LADDER = (1e-2, 1e-3, 1e-4, 1e-5, 1e-6)
ACCURACY = 1e-3  # exit T within 0.1 % of the truth
BUDGET = 60.0  # s: a BDF rung that takes longer is abandoned (reported as failed)


@dataclass
class Problem:
    name: str
    mech: object
    gas: MixtureGas
    ctgas: object
    duct: Duct
    addition: MassAddition
    entry: dict
    y0: np.ndarray
    fuel: int
    fuel_injected: float


def build(name):
    c = CASES[name]
    mech = load_mechanism(c["mech"])
    gas = MixtureGas(mech)
    ctgas = ct.Solution(_resolve(c["mech"]), transport_model=None)
    names = list(mech.species_names)
    assert names == list(ctgas.species_names)
    Wk = mech.molecular_weights
    Y = np.zeros(len(names))
    for sp, v in c["air"].items():
        Y[names.index(sp)] = v
    if c["air_basis"] == "mole":
        Y = Y * Wk / np.sum(Y * Wk)
    Y = Y / Y.sum()
    ifuel = names.index(c["fuel"])
    # stoichiometric fuel/air mass ratio: o2_per_fuel mol O2 per mol fuel
    f_st = Wk[ifuel] / (c["o2_per_fuel"] * Wk[names.index("O2")] / Y[names.index("O2")])
    duct = Duct(np.array([0.0, 0.75, X_END]), np.array([H0, H0, H0 * c["area_ratio"]]), WIDTH)
    T0, p0 = c["T0"], c["p0"]
    W = 1.0 / np.sum(Y / Wk)
    rho0 = p0 * W / (R_U * T0)
    cp = np.sum(Y * gas.cp_species(T0))
    R = R_U / W
    u0 = c["M0"] * np.sqrt(cp / (cp - R) * R * T0)
    mdot_air = rho0 * u0 * H0 * WIDTH
    fuel_injected = c["phi"] * f_st * mdot_air
    Yf = np.zeros(len(names))
    Yf[ifuel] = 1.0
    add = MassAddition.with_profile(X_INJ, L_MIX, ETA_MIX * fuel_injected, Yf, c["T_fuel"],
                                    c["u_fuel"], mixing.profile("rogers"))
    entry = {"p": p0, "T": T0, "u": u0, "Y": Y}
    y0 = np.concatenate([[rho0, u0, T0], Y])
    return Problem(name, mech, gas, ctgas, duct, add, entry, y0, ifuel, fuel_injected)


def breaks(prob):
    """The break stations of :func:`solve_combustor` (entry, duct stations, injector, mixing
    profile kinks, end of mixing, exit)."""
    segs = _segments(prob.duct, (prob.addition,), X_END)
    return [float(np.real(s[0])) for s in segs] + [X_END]


# --------------------------------------------------------------------------------------------
# Reference: the same equations with Cantera thermo and kinetics.


class CanteraRHS:
    """d/dx (rho, u, T, Y) of the quasi-1-D flow (combustor module docstring), Cantera inside."""

    def __init__(self, prob):
        self.g = prob.ctgas
        self.duct = prob.duct
        self.add = prob.addition
        self.Wk = self.g.molecular_weights.copy()
        g = self.g
        g.TPY = self.add.T, 1e5, self.add.Y
        self.h0_inj = g.enthalpy_mass + 0.5 * self.add.u_axial**2
        self.calls = 0

    def state(self, y):
        g = self.g
        g.set_unnormalized_mass_fractions(y[3:])
        g.TD = y[2], y[0]

    deadline = float("inf")

    def __call__(self, x, y):
        self.calls += 1
        if self.calls % 256 == 0 and time.perf_counter() > self.deadline:
            raise TimeoutError(f"BDF took more than {BUDGET:.0f} s (abandoned)")
        g, Wk = self.g, self.Wk
        rho, u, T = y[0], y[1], y[2]
        Y = y[3:]
        self.state(y)
        A, dA, P = self.duct.geometry(x)
        mdot = rho * u * A
        W = g.mean_molecular_weight
        R = R_U / W
        p = rho * R * T
        h_k = g.partial_molar_enthalpies / Wk
        cp = g.cp_mass
        h = float(np.dot(Y, h_k))
        r = self.add.rate(x)
        m_add = r
        mom = -r * (u - self.add.u_axial)
        en = r * (self.h0_inj - h - 0.5 * u * u)
        sp = r * (self.add.Y - Y)
        gam = cp / (cp - R)
        mom -= 0.5 * WALLS.cf * rho * u * u * P
        m2 = u * u / (gam * R * T)
        t_aw = T * (1.0 + WALLS.Pr ** (1.0 / 3.0) * 0.5 * (gam - 1.0) * m2)
        en += 0.5 * WALLS.cf * WALLS.Pr ** (-2.0 / 3.0) * rho * u * cp * (WALLS.T_wall - t_aw) * P
        S = g.net_production_rates * Wk
        dY = (sp + A * S) / mdot
        dW = -W * W * np.dot(dY, 1.0 / Wk)
        F = mom / A
        E = en / mdot - np.dot(h_k, dY)
        coef = rho * (u * u - gam * R * T) / (gam * u)
        du = (F - p * (m_add / mdot - dA / A + E / (cp * T) - dW / W)) / coef
        dT = (E - u * du) / cp
        drho = rho * (m_add / mdot - du / u - dA / A)
        out = np.empty_like(y)
        out[0], out[1], out[2], out[3:] = drho, du, dT, dY
        return out

    def mach(self, y):
        self.state(y)
        g = self.g
        return y[1] / np.sqrt(g.cp_mass / g.cv_mass * R_U / g.mean_molecular_weight * y[2])


def solve_reference(prob, rtol, atol, analytic_jac):
    """BDF piecewise between the break stations; returns exit state and counts."""
    f = CanteraRHS(prob)

    def choke(x, y):
        return f.mach(y) - 1.0

    choke.terminal = True
    choke.direction = -1
    y = prob.y0.copy()
    nst = njev = 0
    t = time.perf_counter()
    f.deadline = t + BUDGET
    for a, b, seg_duct, seg_adds in _segments(prob.duct, (prob.addition,), X_END):
        jac = None
        if analytic_jac:  # our compiled Jacobian, in x (sigma = x with a = 0, span = 1)
            jac = _CompiledSegment(prob.gas, 0.0, 1.0, seg_duct, seg_adds, WALLS, False).pair()[1]
        sol = solve_ivp(f, (a, b), y, method="BDF", rtol=rtol, atol=atol, jac=jac, events=choke)
        if sol.status != 0:
            raise RuntimeError(f"BDF: {sol.message} (status {sol.status}) at x = {sol.t[-1]}")
        nst += len(sol.t) - 1
        njev += sol.njev
        y = sol.y[:, -1]
    wall = time.perf_counter() - t
    nfev = f.calls  # includes the finite-difference Jacobian columns (and the event's none)
    A_e = prob.duct.geometry(X_END)[0]
    p = y[0] * R_U * np.sum(y[3:] / prob.mech.molecular_weights) * y[2]
    return dict(wall=wall, nfev=nfev, njev=njev, nst=nst, T=y[2], p=p, M=f.mach(y), A=A_e)


def solve_ours(prob, rtol, atol, complex_step=False):
    entry = dict(prob.entry)
    if complex_step:
        entry["T"] = entry["T"] + 1e-30j
    t = time.perf_counter()
    r = solve_combustor(prob.gas, prob.duct, entry, X_END, additions=(prob.addition,),
                        walls=WALLS, fuel=prob.fuel, fuel_injected=prob.fuel_injected,
                        rtol=rtol, atol=atol, n_out=31)
    wall = time.perf_counter() - t
    e = r.exit
    out = dict(wall=wall, nfev=r.n_fev, njev=r.n_jev, nst=r.n_steps, T=np.real(e["T"]),
               p=np.real(e["p"]), M=np.real(e["mach"]), eff=np.real(r.combustion_efficiency),
               ign=r.ignition_x)
    if complex_step:
        out["dT_dT0"] = np.imag(e["T"]) / 1e-30
        out["dM_dT0"] = np.imag(e["mach"]) / 1e-30
    return out


def warm_up(prob):
    solve_ours(prob, 1e-3, 1e-10)  # loads (or compiles) the numba kernels
    solve_ours(prob, 1e-3, 1e-10, complex_step=True)
    x, y = 0.3, prob.y0
    rhs(x, y, prob.gas, prob.duct, (prob.addition,), WALLS)
    rhs(x, y.astype(complex), prob.gas, prob.duct, (prob.addition,), WALLS)
    combustor_jacobian(x, y, prob.gas, prob.duct, (prob.addition,), WALLS)
    CanteraRHS(prob)(x, y)


def attempt(solver, *args, **kw):
    """Run a solve; a failure (integrator error) is recorded, not raised."""
    try:
        return solver(*args, **kw)
    except Exception as err:  # noqa: BLE001 - any failure of a ladder rung is reported
        msg = " ".join(ln for ln in str(err).splitlines() if ln.strip("* "))
        return dict(fail=f"{type(err).__name__}: {msg[:90]}")


def loosest(rows, truth, keys=("T",)):
    """Loosest ladder rung such that it and every tighter rung meet the accuracy target."""
    best = None
    for rt in sorted(rows, reverse=False):  # tight to loose
        if "fail" not in rows[rt] and all(
                abs(rows[rt][k] / truth[k] - 1.0) <= ACCURACY for k in keys):
            best = rt
        else:
            break
    return best


def fastest_accurate(rows, truth, keys=("T",)):
    """The fastest rung among the loosest accurate one and every tighter rung (None if none)."""
    lo = loosest(rows, truth, keys)
    if lo is None:
        return None
    return min((rt for rt in rows if rt <= lo), key=lambda rt: rows[rt]["wall"])


def fmt(label, d, ref):
    if "fail" in d:
        return f"  {label:<34s} FAILED {d['fail']}"
    return (f"  {label:<34s} {d['wall']:8.3f} {d['nfev']:7d} {d['njev']:6d} {d['nst']:6d} "
            f"{d['T']:9.2f} {d['p'] / 1e5:8.4f} {d['M']:7.4f}  "
            f"{d['T'] / ref['T'] - 1:+.1e} {d['p'] / ref['p'] - 1:+.1e} "
            f"{d['M'] / ref['M'] - 1:+.1e}")


HEAD = ("  {:<34s} {:>8s} {:>7s} {:>6s} {:>6s} {:>9s} {:>8s} {:>7s}  {:>8s} {:>8s} {:>8s}"
        .format("method (rtol)", "wall s", "RHS", "jev", "steps", "T_exit", "p bar", "M",
                "dT/T", "dp/p", "dM/M"))


def run_case(name):
    prob = build(name)
    warm_up(prob)
    print(f"\n=== {name}: {prob.mech.source.split('/')[-1]} ({len(prob.y0) - 3} species, "
          f"{len(prob.mech.equations)} reactions), {CASES[name]}")
    truth = solve_ours(prob, 1e-8, 1e-13)
    tight_ref = solve_reference(prob, 1e-8, 1e-13, analytic_jac=False)
    print(f"  truth: ours rtol 1e-8 T_exit {truth['T']:.4f} K (ignition x {truth['ign']:.3f} m,"
          f" combustion eff. {truth['eff']:.3f}); BDF+Cantera rtol 1e-8: {tight_ref['T']:.4f} K"
          f" (rel. diff {tight_ref['T'] / truth['T'] - 1:+.1e})")
    rows = {"ours": {}, "bdf_fd": {}, "bdf_fd_a": {}, "bdf_jac": {},
            "bdf_jac_a": {}}
    print(HEAD)
    for rt in LADDER:
        rows["ours"][rt] = attempt(solve_ours, prob, rt, 1e-10)
        rows["bdf_fd"][rt] = attempt(solve_reference, prob, rt, 1e-10, analytic_jac=False)
        rows["bdf_fd_a"][rt] = attempt(solve_reference, prob, rt, 1e-3 * rt, analytic_jac=False)
        rows["bdf_jac"][rt] = attempt(solve_reference, prob, rt, 1e-10, analytic_jac=True)
        rows["bdf_jac_a"][rt] = attempt(solve_reference, prob, rt, 1e-3 * rt, analytic_jac=True)
        for k, lab in (("ours", "ours real"), ("bdf_fd", "BDF FD-jac atol 1e-10"),
                       ("bdf_fd_a", "BDF FD-jac atol 1e-3 rtol"),
                       ("bdf_jac", "BDF our-jac atol 1e-10"),
                       ("bdf_jac_a", "BDF our-jac atol 1e-3 rtol")):
            print(fmt(f"{lab} ({rt:.0e})", rows[k][rt], truth))
    chosen = {k: fastest_accurate(v, truth) for k, v in rows.items()}
    rt_ours = chosen["ours"]
    real_again = rows["ours"][rt_ours]
    cs = attempt(solve_ours, prob, rt_ours, 1e-10, complex_step=True)
    print(fmt(f"ours complex step ({rt_ours:.0e})", cs, truth))
    if rt_ours != 1e-4:
        cs4 = attempt(solve_ours, prob, 1e-4, 1e-10, complex_step=True)
        print(fmt("ours complex step (1e-04)", cs4, truth))
        if "fail" not in cs4:
            print(f"  complex/real at rtol 1e-4: {cs4['wall'] / rows['ours'][1e-4]['wall']:.2f}x")
    parts = []
    for rt in LADDER:
        bdf = [rows[k][rt]["wall"] for k in rows if k[:3] == "bdf" and "fail" not in rows[k][rt]]
        if "fail" not in rows["ours"][rt] and bdf:
            parts.append(f"{rt:.0e}: {rows['ours'][rt]['wall'] / min(bdf):.2f}")
    print("  at equal rtol, ours real / fastest BDF wall time: " + ", ".join(parts))
    ref_key = min((k for k in chosen if k.startswith("bdf") and chosen[k] is not None),
                  key=lambda k: rows[k][chosen[k]]["wall"])
    ref = rows[ref_key][chosen[ref_key]]
    print(f"\n  equal accuracy (|dT/T| <= {ACCURACY:.0e} here and at every tighter rung): "
          + ", ".join(f"{k} rtol {v:.0e}" if v else f"{k} none" for k, v in chosen.items()))
    print("  side by side:")
    print(HEAD)
    print(fmt(f"reference {ref_key} ({chosen[ref_key]:.0e})", ref, truth))
    print(fmt(f"ours real ({rt_ours:.0e})", real_again, truth))
    print(fmt(f"ours complex step ({rt_ours:.0e})", cs, truth))
    speed = ref["wall"] / real_again["wall"]
    print(f"  TARGET real >= 5x faster than reference: {speed:.2f}x -> "
          f"{'MET' if speed >= 5 else 'NOT MET'}")
    if "fail" in cs:
        cs_ratio = float("nan")
        print("  TARGET complex step <= 2.5x real: NOT MET (the complex-step solve fails)")
    else:
        cs_ratio = cs["wall"] / real_again["wall"]
        print(f"  complex-step vs real exit: dT {cs['T'] - real_again['T']:+.1e} K; "
              f"d T_exit/d T0 = {cs['dT_dT0']:.5f}, d M_exit/d T0 = {cs['dM_dT0']:.3e} /K")
        print(f"  TARGET complex step <= 2.5x real: {cs_ratio:.2f}x -> "
              f"{'MET' if cs_ratio <= 2.5 else 'NOT MET'}")
    # Stricter reading of "equal accuracy": exit T, p and M all within 0.1 %.
    strict = {k: fastest_accurate(v, truth, ("T", "p", "M")) for k, v in rows.items()}
    ok = [k for k in strict if k[:3] == "bdf" and strict[k] is not None]
    if strict["ours"] is not None and ok:
        k2 = min(ok, key=lambda k: rows[k][strict[k]]["wall"])
        s2 = rows[k2][strict[k2]]["wall"] / rows["ours"][strict["ours"]]["wall"]
        print(f"  (stricter: exit T, p and M all within 0.1 %: reference {k2} rtol "
              f"{strict[k2]:.0e} {rows[k2][strict[k2]]['wall']:.3f} s, ours rtol "
              f"{strict['ours']:.0e} {rows['ours'][strict['ours']]['wall']:.3f} s: "
              f"{s2:.2f}x -> {'MET' if s2 >= 5 else 'NOT MET'})")
    return dict(speed=speed, cs_ratio=cs_ratio)


def main(argv):
    names = argv or list(CASES)
    res = {n: run_case(n) for n in names}
    print("\nsummary:")
    for n, r in res.items():
        print(f"  {n:6s} real speed-up vs reference {r['speed']:6.2f}x (target >= 5) "
              f"{'MET' if r['speed'] >= 5 else 'NOT MET'}; complex/real {r['cs_ratio']:.2f}x "
              f"(target <= 2.5) {'MET' if r['cs_ratio'] <= 2.5 else 'NOT MET'}"
              + (" (complex-step solve failed)" if r["cs_ratio"] != r["cs_ratio"] else ""))


if __name__ == "__main__":
    main(sys.argv[1:])
