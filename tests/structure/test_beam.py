"""Free-free beam of the SMB (astpe_mdao.structure.beam).

References
----------
* ``../shared/reference/atmosphere_thermal_structure.md`` section 5.1: free-free uniform
  Euler-Bernoulli beam, roots of ``cos(bL) cosh(bL) = 1``, mode shape
  ``cosh bx + cos bx - sigma (sinh bx + sin bx)``, dimensional check (L = 10 m, EI = 1e7 N m^2,
  m = 100 kg/m: 11.2603, 31.0394, 60.8497 Hz); the roots agree with Blevins, *Formulas for
  Natural Frequency and Mode Shape* (1979), Table 8-1.
* Stepped and Timoshenko beams: an independent transfer-matrix method written here, with the
  exact field matrix ``expm(A L)`` of each uniform segment for the state ``[w, psi, M, V]`` of the
  Timoshenko equations (Han, Benaroya and Wei, "Dynamics of transversely vibrating beams using
  four engineering theories", J. Sound Vib. 225(5), 1999, eqs. 47-48; Euler-Bernoulli when the
  shear flexibility term is dropped), and the roots of the free-free determinant by brentq.
* Element closed forms: Przemieniecki, *Theory of Matrix Structural Analysis* (1968), eqs. 11.29
  (stiffness) and 11.42 (consistent mass); Timoshenko stiffness: Przemieniecki eq. 5.116 (the
  same as Friedman and Kosmatka, Computers & Structures 47(3), 1993).
"""

import numpy as np
import pytest
import scipy.linalg
from scipy.optimize import brentq

from astpe_mdao.structure import beam

# Roots b_n L of cos cosh = 1 and sigma_n (reference section 5.1; Blevins Table 8-1).
BETA_L = np.array([4.730040745, 7.853204624, 10.995607838, 14.137165491, 17.278759657])
SIGMA = np.array([0.982502215, 1.000777312, 0.999966450, 1.000001450, 0.999999937])
L, EI0, M0 = 10.0, 1e7, 100.0


def _exact_roots(n):
    f = lambda b: np.cos(b) * np.cosh(b) - 1.0  # noqa: E731
    return np.array(
        [
            brentq(f, (k + 0.5) * np.pi - 0.3, (k + 0.5) * np.pi + 0.3, xtol=1e-15)
            for k in range(1, n + 1)
        ]
    )


def _exact_freq(n, L=L, EI=EI0, m=M0):
    return _exact_roots(n) ** 2 * np.sqrt(EI / (m * L**4)) / (2 * np.pi)


# Round-off of the dense generalised eigensolver. scipy.linalg.eigh reduces K phi = lam M phi to
# the standard problem L^-1 K L^-T (M = L L^T), whose norm is lam_max; a backward-stable solver
# perturbs it by ~ p eps lam_max, so |d lam_k| <= p eps lam_max and the angle of phi_k moves by
# <= p eps lam_max / gap_k (Parlett, *The Symmetric Eigenvalue Problem*, 1998, thms. 4.6.1 and
# 11.7.1; Golub and Van Loan, *Matrix Computations*, 4th ed., sec. 8.7). p is a modest growth
# factor of the reduction; P_EIG = 10 covers it (the observed constant is below 1 on the Haswell,
# Sandybridge and Prescott OpenBLAS kernels). The rounding order, and so the result within this
# bound, changes with the BLAS kernel and thread count.
P_EIG = 10.0
EPS = np.finfo(float).eps


def _eig_roundoff(x, EI, m, **kw):
    """``P_EIG eps lam_max`` of the assembled pencil: the absolute round-off of each eigenvalue."""
    K, M = beam.assemble(x, EI, m, **kw)
    n = K.shape[0]
    lam_max = scipy.linalg.eigh(K, M, eigvals_only=True, subset_by_index=(n - 1, n - 1))[0]
    return P_EIG * EPS * lam_max


def _exact_shape(bl, x, L=L):
    b = bl / L
    s = (np.cosh(bl) - np.cos(bl)) / (np.sinh(bl) - np.sin(bl))
    w = np.cosh(b * x) + np.cos(b * x) - s * (np.sinh(b * x) + np.sin(b * x))
    w = w / np.max(np.abs(w))
    return w * np.sign(w[-1])


# --------------------------------------------------------------------- transfer-matrix reference
def _tmm_det(omega, segments):
    """Free-free determinant of a chain of uniform segments (EI, m, length, rhoI, kGA or None)."""
    T = np.eye(4)
    for EI, m, ls, rho_i, kga in segments:
        A = np.zeros((4, 4))
        A[0, 1] = 1.0
        if kga is not None:
            A[0, 3] = 1.0 / kga
        A[1, 2] = 1.0 / EI
        A[2, 3] = -1.0
        A[2, 1] = -rho_i * omega**2
        A[3, 0] = -m * omega**2
        T = scipy.linalg.expm(A * ls) @ T
    # free ends: M = V = 0 at both; unknown [w, psi] at the start.
    return np.linalg.det(T[2:4, 0:2])


def _tmm_freqs(segments, n, omega_max, n_grid=400):
    om = np.linspace(omega_max * 1e-3, omega_max, n_grid)
    d = np.array([_tmm_det(o, segments) for o in om])
    roots = []
    for i in np.nonzero(np.sign(d[:-1]) != np.sign(d[1:]))[0]:
        roots.append(brentq(_tmm_det, om[i], om[i + 1], args=(segments,), xtol=1e-14, rtol=1e-15))
        if len(roots) == n:
            break
    assert len(roots) == n
    return np.array(roots)


# ---------------------------------------------------------------------------- uniform beam
def test_reference_roots_are_the_frequency_equation_roots():
    assert np.allclose(_exact_roots(5), BETA_L, rtol=0, atol=1e-9)
    bl = _exact_roots(5)
    sig = (np.cosh(bl) - np.cos(bl)) / (np.sinh(bl) - np.sin(bl))
    assert np.allclose(sig, SIGMA, rtol=0, atol=1e-9)


def test_uniform_free_free_frequencies_and_shapes():
    x = np.linspace(0.0, L, 101)
    md = beam.free_free_modes(x, EI0, M0, 6)
    fa = _exact_freq(5)
    err = np.abs(md.freq[:5] - fa) / fa
    assert np.all(err < 1e-6), err
    # dimensional check of the reference (5 significant figures)
    assert np.allclose(md.freq[:3], [11.2603, 31.0394, 60.8497], rtol=0, atol=6e-5)
    assert np.allclose(md.omega, 2 * np.pi * md.freq)
    assert np.all(np.diff(md.freq) > 0)
    for j, bl in enumerate(_exact_roots(5)):
        ws = _exact_shape(bl, x)
        assert np.max(np.abs(md.shape[j] - ws)) < 1e-6
        assert md.shape[j, -1] > 0 and np.isclose(np.max(np.abs(md.shape[j])), 1.0)
        # slope against the analytic derivative, same scaling
        b = bl / L
        s = (np.cosh(bl) - np.cos(bl)) / (np.sinh(bl) - np.sin(bl))
        raw = np.cosh(b * x) + np.cos(b * x) - s * (np.sinh(b * x) + np.sin(b * x))
        draw = b * (np.sinh(b * x) - np.sin(b * x) - s * (np.cosh(b * x) + np.cos(b * x)))
        scale = np.sign(raw[-1]) / np.max(np.abs(raw))
        assert np.max(np.abs(md.slope[j] - scale * draw)) < 1e-6 * b
    # generalised mass of the max-normalised shapes: the analytic shape has int phi^2 dx = L and
    # max |phi| = 2 (at the ends), so int m (phi / 2)^2 dx = m L / 4 (Blevins Table 8-1)
    assert np.allclose(md.gen_mass[:3], M0 * L / 4, rtol=1e-6, atol=0)
    assert np.allclose(md.gen_mass[:5], M0 * L / 4, rtol=3e-6, atol=0)
    # the mass-normalised modes
    K, M = beam.assemble(x, EI0, M0)
    n = md.shape.shape[1]
    phi = np.zeros((2 * n, 6))
    phi[0::2], phi[1::2] = md.shape_mass_normalised.T, md.slope_mass_normalised.T
    assert np.allclose(phi.T @ M @ phi, np.eye(6), atol=1e-10)
    lam = md.omega**2
    assert np.allclose(phi.T @ K @ phi, np.diag(lam), rtol=1e-8, atol=1e-8 * lam[-1])
    assert np.allclose(md.shape_mass_normalised, md.shape / np.sqrt(md.gen_mass)[:, None])


@pytest.mark.parametrize("mode", [0, 1, 2])
def test_frequency_error_is_fourth_order(mode):
    fa = _exact_freq(3)[mode]
    errs = []
    for ne in (8, 16, 32):
        md = beam.free_free_modes(np.linspace(0, L, ne + 1), EI0, M0, 3)
        errs.append((md.freq[mode] - fa) / fa)
    errs = np.array(errs)
    assert np.all(errs > 0)  # consistent mass: upper bound (Rayleigh-Ritz)
    order = np.log2(errs[:-1] / errs[1:])
    assert np.all((order > 3.7) & (order < 4.3)), order


def test_rigid_body_modes_and_mass_properties():
    x = np.linspace(0.0, L, 41)
    md = beam.free_free_modes(x, EI0, M0, 3)
    assert np.isclose(md.mass, M0 * L, rtol=1e-14)
    assert np.isclose(md.x_cg, L / 2, rtol=1e-14)
    assert np.isclose(md.I_yy, M0 * L**3 / 12, rtol=1e-13)
    assert np.allclose(md.rigid_shapes[0], 1.0)
    assert np.allclose(md.rigid_shapes[1], x - L / 2)
    # full spectrum: exactly two (numerically) zero eigenvalues, the first elastic one matches
    K, M = beam.assemble(x, EI0, M0)
    lam = scipy.linalg.eigh(K, M, eigvals_only=True)
    # the rigid pair: |lam| <= P_EIG eps lam_max (~4e-9 lam_2 here); 1e-6 lam_2 is the module's test
    assert np.all(np.abs(lam[:2]) < 1e-6 * lam[2])
    # two solver paths (full spectrum and subset): each lam within eps lam_max, omega half of it
    rtol = _eig_roundoff(x, EI0, M0) / lam[2]
    assert np.isclose(np.sqrt(lam[2]), md.omega[0], rtol=rtol, atol=0)
    # elastic modes carry no net momentum or angular momentum
    R = beam.rigid_body_vectors(x)
    phi = np.zeros((2 * x.size, 3))
    phi[0::2], phi[1::2] = md.shape.T, md.slope.T
    assert np.max(np.abs(R.T @ M @ phi)) < 1e-9 * M0 * L * L
    # generalized_eigh returns the rigid pair exactly
    lam2, phi2 = beam.generalized_eigh(K, M, n=4, rigid=R)
    assert lam2[0] == 0.0 and lam2[1] == 0.0
    assert np.allclose(phi2.T @ M @ phi2, np.eye(4), atol=1e-8)  # eigh round-off (elastic)


def test_nonuniform_mass_properties_with_point_masses():
    x = np.array([0.0, 1.0, 2.5, 4.0, 7.0, 8.0])
    m = np.array([50.0, 80.0, 120.0, 60.0, 30.0])
    pms = [(3.3, 200.0, 15.0), (7.6, 40.0)]
    md = beam.free_free_modes(x, 1e7, m, 2, point_masses=pms, rotary_inertia=0.5 * m)
    xm = 0.5 * (x[1:] + x[:-1])
    l = np.diff(x)
    mass = np.sum(m * l) + 240.0
    s1 = np.sum(m * l * xm) + 200 * 3.3 + 40 * 7.6
    i0 = np.sum(m * (x[1:] ** 3 - x[:-1] ** 3) / 3) + 200 * 3.3**2 + 40 * 7.6**2 + 15.0
    i0 += np.sum(0.5 * m * l)
    assert np.isclose(md.mass, mass, rtol=1e-14)
    assert np.isclose(md.x_cg, s1 / mass, rtol=1e-14)
    assert np.isclose(md.I_yy, i0 - mass * (s1 / mass) ** 2, rtol=1e-12)


def test_midspan_point_mass_leaves_antisymmetric_modes():
    x = np.linspace(0.0, L, 41)
    base = beam.free_free_modes(x, EI0, M0, 4)
    md = beam.free_free_modes(x, EI0, M0, 4, point_masses=[(L / 2, 300.0, 0.0)])
    # exact in exact arithmetic; two solves, each omega_k to (eps lam_max / lam_k) / 2 relative
    d_lam = max(_eig_roundoff(x, EI0, M0), _eig_roundoff(x, EI0, M0, point_masses=[(L / 2, 300.0)]))
    # 2e-8 and 2e-9 here; a mass 1 cm off-centre moves them by 1e-5
    rtol = d_lam / base.omega[[1, 3]] ** 2
    assert np.all(np.abs(md.freq[[1, 3]] - base.freq[[1, 3]]) <= rtol * base.freq[[1, 3]])
    assert np.all(md.freq[[0, 2]] < base.freq[[0, 2]] * (1 - 1e-3))
    # the same point mass inside an element (no node at L/2, consistent Hermite distribution):
    # the same frequencies up to the discretisation (the kink at the mass lies inside an element)
    x2 = np.linspace(0.0, L, 42)
    md2 = beam.free_free_modes(x2, EI0, M0, 4, point_masses=[(L / 2, 300.0)])
    assert np.allclose(md2.freq, md.freq, rtol=5e-5)


# ------------------------------------------------------------------- nonuniform and Timoshenko
def test_stepped_beam_against_transfer_matrix():
    # three uniform segments (EI, m, length)
    segs = [(2.0e7, 150.0, 3.0), (1.0e7, 100.0, 4.0), (0.4e7, 60.0, 3.0)]
    ref = _tmm_freqs([(e, m, ls, 0.0, None) for e, m, ls in segs], 4, omega_max=800.0)
    x, EI, m = [np.zeros(1)], [], []
    for e, mm, ls in segs:
        ne = int(round(100 * ls / 10))
        x.append(x[-1][-1] + np.linspace(0, ls, ne + 1)[1:])
        EI += [e] * ne
        m += [mm] * ne
    md = beam.free_free_modes(np.concatenate(x), np.array(EI), np.array(m), 4)
    err = np.abs(md.omega - ref) / ref
    assert np.all(err < 1e-6), err


def test_tmm_reference_reproduces_the_uniform_roots():
    ref = _tmm_freqs([(EI0, M0, L, 0.0, None)], 4, omega_max=700.0)
    assert np.allclose(ref / (2 * np.pi), _exact_freq(4), rtol=1e-10)


def _thick_beam(slenderness=10.0, nu=0.3, kappa=5.0 / 6.0):
    r = L / slenderness  # radius of gyration
    rho_i = M0 * r**2
    kga = kappa * EI0 / r**2 / (2 * (1 + nu))
    return rho_i, kga


def test_timoshenko_limits_to_euler_bernoulli():
    x = np.linspace(0.0, L, 41)
    eb = beam.free_free_modes(x, EI0, M0, 4)
    tk = beam.free_free_modes(x, EI0, M0, 4, shear_stiffness=1e12 * EI0, rotary_inertia=0.0)
    # the residual shear parameter Phi = 12 EI / (kGA l^2) ~ 2e-10 changes K by O(Phi); on top,
    # two eigen solves, each omega_k within (eps lam_max / lam_k) / 2 and each max-normalised
    # shape within eps lam_max / gap_k (gap to the neighbouring eigenvalue, the rigid pair at 0)
    phi_sh = 12.0 / (1e12 * np.diff(x)[0] ** 2)
    d_lam = _eig_roundoff(x, EI0, M0, shear_stiffness=1e12 * EI0)
    lam = eb.omega**2
    rtol = phi_sh + d_lam / lam  # 4e-8 for the first mode, 2e-9 for the fourth
    assert np.all(np.abs(tk.freq - eb.freq) <= rtol * eb.freq), (tk.freq - eb.freq) / eb.freq
    gap = np.minimum(np.diff(np.r_[0.0, lam]), np.diff(np.r_[lam, np.inf]))
    atol = phi_sh + 2 * d_lam / gap
    assert np.all(np.max(np.abs(tk.shape - eb.shape), axis=1) <= atol)


def test_timoshenko_thick_beam_against_frequency_equation():
    # slenderness L / r = 10 (a very thick beam): the frequencies drop to 0.75-0.30 of E-B
    rho_i, kga = _thick_beam()
    ref = _tmm_freqs([(EI0, M0, L, rho_i, kga)], 4, omega_max=500.0, n_grid=500)
    om = []
    for ne in (50, 100):
        x = np.linspace(0.0, L, ne + 1)
        om.append(
            beam.free_free_modes(x, EI0, M0, 4, rotary_inertia=rho_i, shear_stiffness=kga).omega
        )
    err = (np.array(om) - ref) / ref
    assert np.all(err[1] > 0) and np.all(err[1] < 3e-4), err
    # elements much shorter than the section (Phi >> 1): the IIE functions tend to linear ones
    # and the frequency error is second order; Richardson's extrapolation then agrees to 1e-6
    order = np.log2(err[0] / err[1])
    assert np.all((order > 1.9) & (order < 2.1)), order
    rich = (4 * om[1] - om[0]) / 3
    assert np.all(np.abs(rich - ref) / ref < 1e-6), (rich - ref) / ref
    fa = 2 * np.pi * _exact_freq(4)
    assert np.all(om[1] < fa * (1 - 1e-2))
    # the reduction grows with the mode number (shear and rotary inertia, Han et al. 1999)
    assert np.all(np.diff(om[1] / fa) < 0)


def test_element_matrices_match_closed_forms():
    l, EI, m, rho_i, kga = 0.7, 3.0e6, 40.0, 2.5, 8.0e7
    K, M = beam.assemble(np.array([0.0, l]), EI, m)
    Kc = (
        EI
        / l**3
        * np.array(
            [
                [12, 6 * l, -12, 6 * l],
                [6 * l, 4 * l**2, -6 * l, 2 * l**2],
                [-12, -6 * l, 12, -6 * l],
                [6 * l, 2 * l**2, -6 * l, 4 * l**2],
            ]
        )
    )
    Mc = (
        m
        * l
        / 420
        * np.array(
            [
                [156, 22 * l, 54, -13 * l],
                [22 * l, 4 * l**2, 13 * l, -3 * l**2],
                [54, 13 * l, 156, -22 * l],
                [-13 * l, -3 * l**2, -22 * l, 4 * l**2],
            ]
        )
    )
    assert np.allclose(K, Kc, rtol=1e-13, atol=1e-13 * np.abs(Kc).max())
    assert np.allclose(M, Mc, rtol=1e-13, atol=1e-15 * m)
    # Rayleigh rotary inertia (Przemieniecki eq. 11.43)
    _, Mr = beam.assemble(np.array([0.0, l]), EI, m, rotary_inertia=rho_i)
    Rc = (
        rho_i
        / (30 * l)
        * np.array(
            [
                [36, 3 * l, -36, 3 * l],
                [3 * l, 4 * l**2, -3 * l, -(l**2)],
                [-36, -3 * l, 36, -3 * l],
                [3 * l, -(l**2), -3 * l, 4 * l**2],
            ]
        )
    )
    assert np.allclose(Mr - M, Rc, rtol=1e-12, atol=1e-14)
    # Timoshenko stiffness
    Kt, _ = beam.assemble(np.array([0.0, l]), EI, m, shear_stiffness=kga)
    p = 12 * EI / (kga * l**2)
    Kt_c = (
        EI
        / ((1 + p) * l**3)
        * np.array(
            [
                [12, 6 * l, -12, 6 * l],
                [6 * l, (4 + p) * l**2, -6 * l, (2 - p) * l**2],
                [-12, -6 * l, 12, -6 * l],
                [6 * l, (2 - p) * l**2, -6 * l, (4 + p) * l**2],
            ]
        )
    )
    assert np.allclose(Kt, Kt_c, rtol=1e-12, atol=1e-12 * np.abs(Kt_c).max())


def test_shapes_at_interpolates_the_fe_solution():
    x = np.linspace(0.0, L, 101)
    md = beam.free_free_modes(x, EI0, M0, 3)
    w, th = beam.shapes_at(md, x)
    assert np.allclose(w, md.shape, atol=1e-14) and np.allclose(th, md.slope, atol=1e-14)
    xs = np.linspace(0.0, L, 257)
    w, th = beam.shapes_at(md, xs)
    for j, bl in enumerate(_exact_roots(3)):
        assert np.max(np.abs(w[j] - _exact_shape(bl, xs) * 1.0)) < 2e-6
    wm, _ = beam.shapes_at(md, xs, mass_normalised=True)
    assert np.allclose(wm, w / np.sqrt(md.gen_mass)[:, None])
    # complex step in x: dw/dx is the interpolated rotation
    h = 1e-30
    wc, _ = beam.shapes_at(md, xs[1:-1] + 1j * h)
    assert np.allclose(np.imag(wc) / h, th[:, 1:-1], rtol=1e-12, atol=1e-12)
    with pytest.raises(ValueError, match="x"):
        beam.shapes_at(md, [L + 1.0])


# ------------------------------------------------------------------------------ derivatives
def _fd(f, p0, rel=1e-3):
    """Fourth-order central difference (Richardson) of f at p0 (step rel * p0)."""
    d = rel * p0
    return (8 * (f(p0 + d) - f(p0 - d)) - (f(p0 + 2 * d) - f(p0 - 2 * d))) / (12 * d)


def _outputs(md):
    return np.concatenate(
        [
            md.freq,
            md.gen_mass,
            md.shape[:, 3],
            md.slope[:, 6],
            md.shape[:, -1],
            md.shape_mass_normalised[:, 8],
            [md.I_yy, md.x_cg, md.mass],
        ]
    )


def _output_scales(md):
    """Magnitude of each entry of :func:`_outputs`: its round-off is relative to these."""
    n = md.freq.size
    return np.concatenate(
        [
            np.abs(md.freq),
            np.abs(md.gen_mass),
            np.ones(n),  # shapes are max-normalised
            np.max(np.abs(md.slope), axis=1),
            np.ones(n),
            np.max(np.abs(md.shape_mass_normalised), axis=1),
            np.abs([md.I_yy, md.x_cg, md.mass]),
        ]
    )


def _fd_tolerance(cs, md, d_rel, d):
    """Bound on ``|cs - fd|`` for :func:`_fd` with step ``d``.

    Truncation: ``d^4 f^(5) / 30``, ~1e-13 |f'| for a relative step of 1e-3 on outputs analytic on
    the scale of the parameter; 1e-8 |cs| allows for it. Round-off: each evaluation of ``f``
    carries ``d_rel`` of its scale (the eigen round-off ``P_EIG eps lam_max / lam_1``: relative
    error of the lowest eigenvalue and, the gaps being >= lam_1, the angle of every shape), which
    the stencil's weights (8 + 8 + 1 + 1) / 12 amplify by 1.5 / d.
    """
    return 1e-8 * np.abs(cs) + 1.5 * d_rel * _output_scales(md) / d


X_D = np.linspace(0.0, L, 11)
EI_D = EI0 * np.linspace(1.5, 0.6, 10)
M_D = M0 * np.linspace(0.8, 1.3, 10)


def _model(EI=EI_D, m=M_D, pm=80.0, xp=6.3):
    return _outputs(beam.free_free_modes(X_D, EI, m, 4, point_masses=[(xp, pm, 5.0)]))


def _model_lam1():
    """Lowest elastic eigenvalue of the derivative test's beam."""
    return beam.free_free_modes(X_D, EI_D, M_D, 1, point_masses=[(6.3, 80.0, 5.0)]).omega[0] ** 2


def _element(arr, e):
    def f(v):
        a = arr.astype(np.result_type(arr, v))
        a[e] = v
        return a

    return f


@pytest.mark.parametrize(
    "name,fn,p0",
    [
        ("EI[4]", lambda v: _model(EI=_element(EI_D, 4)(v)), EI_D[4]),
        ("m[2]", lambda v: _model(m=_element(M_D, 2)(v)), M_D[2]),
        ("point mass", lambda v: _model(pm=v), 80.0),
        ("point-mass x", lambda v: _model(xp=v), 6.3),
    ],
)
def test_complex_step_matches_finite_differences(name, fn, p0):
    cs = [np.imag(fn(p0 + 1j * h)) / h for h in (1e-10, 1e-20, 1e-30)]
    # the step's own error is O((h / p0)^2) < 1e-20; what differs is the rounding of the imaginary
    # parts at the three scales: eps times the amplification of the Nelson solve, <= the
    # eigenvalue round-off ratio below (~1.6e-10 here)
    d_rel = _eig_roundoff(X_D, EI_D, M_D, point_masses=[(6.3, 80.0, 5.0)]) / _model_lam1()
    assert np.allclose(cs[0], cs[2], rtol=d_rel, atol=1e-14 * np.max(np.abs(cs[2])))
    assert np.allclose(cs[1], cs[2], rtol=d_rel, atol=1e-14 * np.max(np.abs(cs[2])))
    rel = 1e-3
    fd = _fd(lambda v: fn(v), p0, rel)
    md = beam.free_free_modes(X_D, EI_D, M_D, 4, point_masses=[(6.3, 80.0, 5.0)])
    tol = _fd_tolerance(cs[2], md, d_rel, rel * p0)
    assert np.all(np.abs(cs[2] - fd) <= tol), (name, np.max(np.abs(cs[2] - fd) / tol))
    # the bound still resolves the derivative: relative to |cs| it is <= 1e-3 where |cs| is not
    # negligible, so a wrong sign or a dropped term fails
    big = np.abs(cs[2]) > 1e-3 * _output_scales(md) / p0
    assert np.all(tol[big] < 1e-3 * np.abs(cs[2][big]))


def test_complex_step_timoshenko_and_nodes():
    rho_i, kga = _thick_beam()

    def f(s):
        x = X_D * s
        return _outputs(
            beam.free_free_modes(x, EI_D, M_D, 4, rotary_inertia=rho_i, shear_stiffness=kga * s)
        )

    cs = np.imag(f(1.0 + 1e-30j)) / 1e-30
    fd = _fd(f, 1.0)
    kw = dict(rotary_inertia=rho_i, shear_stiffness=kga)
    md = beam.free_free_modes(X_D, EI_D, M_D, 4, **kw)
    d_rel = _eig_roundoff(X_D, EI_D, M_D, **kw) / md.omega[0] ** 2
    tol = _fd_tolerance(cs, md, d_rel, 1e-3)
    assert np.all(np.abs(cs - fd) <= tol), np.max(np.abs(cs - fd) / tol)
    big = np.abs(cs) > 1e-3 * _output_scales(md)
    assert np.all(tol[big] < 1e-3 * np.abs(cs[big]))


def test_generalized_eigh_sensitivities_random_pair():
    rng = np.random.default_rng(3)
    n = 8
    A = rng.normal(size=(n, n))
    B = rng.normal(size=(n, n))
    dA, dB = rng.normal(size=(n, n)), rng.normal(size=(n, n))
    K0, dK = A @ A.T + n * np.eye(n), dA + dA.T
    M0, dM = B @ B.T + n * np.eye(n), 0.1 * (dB + dB.T)

    def f(s):
        lam, phi = beam.generalized_eigh(K0 + s * dK, M0 + s * dM, n=5)
        phi = phi * np.sign(np.real(phi[0]))
        return np.concatenate([lam, phi.ravel()])

    cs = np.imag(f(1e-30j)) / 1e-30
    d = 1e-4
    fd = (8 * (f(d) - f(-d)) - (f(2 * d) - f(-2 * d))) / (12 * d)
    assert np.allclose(cs, fd, rtol=1e-7, atol=1e-8)
    lam, phi = beam.generalized_eigh(K0 + 1e-30j * dK, M0 + 1e-30j * dM)
    assert np.allclose(np.real(lam), scipy.linalg.eigh(K0, M0, eigvals_only=True))
    # complex eigh would be wrong (Hermitian interpretation): ours is the symmetric perturbation
    assert np.allclose(np.imag(lam[:5]) / 1e-30, cs[:5])


def test_generalized_eigh_repeated_eigenvalues():
    # a block-diagonal pair with a double eigenvalue split by the perturbation
    K = np.diag([1.0, 2.0, 2.0, 5.0]).astype(complex)
    M = np.eye(4, dtype=complex)
    dK = np.zeros((4, 4))
    dK[1, 1], dK[2, 2], dK[1, 2], dK[2, 1] = 0.3, -0.1, 0.2, 0.2
    lam, phi = beam.generalized_eigh(K + 1e-30j * dK, M)
    expect = np.linalg.eigvalsh(dK[1:3, 1:3])
    assert np.allclose(np.imag(lam[1:3]) / 1e-30, expect)
    assert np.allclose(np.real(lam), [1, 2, 2, 5])


# ------------------------------------------------------------------------------ bad input
@pytest.mark.parametrize(
    "kwargs,match",
    [
        (dict(x_nodes=[0.0, 2.0, 1.0, 3.0]), "x_nodes"),
        (dict(x_nodes=[0.0]), "x_nodes"),
        (dict(EI=np.ones(2)), "EI"),
        (dict(m=np.ones(4)), "m must"),
        (dict(EI=np.array([1.0, 0.0, 1.0])), "EI"),
        (dict(m=np.array([1.0, -1.0, 1.0])), "m must"),
        (dict(rotary_inertia=np.array([1.0, -1.0, 1.0])), "rotary_inertia"),
        (dict(shear_stiffness=np.array([1.0, 0.0, 1.0])), "shear_stiffness"),
        (dict(point_masses=[(5.0, 1.0)]), "point_masses"),
        (dict(point_masses=[(1.0, -1.0)]), "point_masses"),
        (dict(point_masses=[(1.0,)]), "point_masses"),
        (dict(n_modes=0), "n_modes"),
        (dict(n_modes=7), "n_modes"),
    ],
)
def test_bad_input_raises(kwargs, match):
    args = dict(x_nodes=[0.0, 1.0, 2.0, 3.0], EI=np.ones(3), m=np.ones(3), n_modes=2)
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        beam.free_free_modes(**args)
