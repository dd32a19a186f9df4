"""Free-free beam of the SMB: the vehicle as a beam along its body axis, bending in pitch.

The structural model base of AIAA 2010-1122 (sec. II.E) represents the vehicle as a free-free
beam along the body axis ``x`` bending in the pitch plane; its elastic modes feed the aero-servo-
elastic model. This module builds the finite-element model and its modes:

* :func:`assemble` -- global stiffness ``K`` and consistent mass ``M`` of two-node beam elements
  with the DOFs ``[w_0, theta_0, w_1, theta_1, ...]`` (``w`` up, ``theta`` the rotation, equal to
  ``dw/dx`` for Euler-Bernoulli elements). Euler-Bernoulli elements use the Hermite cubics
  (Przemieniecki, *Theory of Matrix Structural Analysis*, 1968, sec. 11.6); Timoshenko elements the
  interdependent interpolation (IIE) of Friedman and Kosmatka, "An improved two-node Timoshenko
  beam finite element", Computers & Structures 47(3), 1993, which reduces to the Hermite cubics
  as the shear parameter ``Phi = 12 EI / (kappa G A l^2)`` goes to zero.
* :func:`generalized_eigh` -- eigenpairs of ``K phi = lam M phi`` with exact first-order
  (complex-step) sensitivities: eigenvalue derivative ``phi^T (dK - lam dM) phi`` and the
  eigenvector derivative by Nelson's method (Nelson, "Simplified calculation of eigenvector
  derivatives", AIAA J. 14(9), 1976).
* :func:`free_free_modes` -- elastic modes, rigid-body properties (mass, cg, pitch inertia).
* :func:`shapes_at` -- mode shapes interpolated with the element shape functions.

Accuracy. Euler-Bernoulli elements with consistent mass give upper-bound frequencies with a
fourth-order error in the element length (``~ (beta l)^4 / 1440`` relative). Timoshenko IIE
elements are exact statically, but once the elements are much shorter than the section
(``Phi >> 1``) their functions tend to linear ones and the frequency error is second order; the
rotation DOFs then carry almost no translational mass, so without ``rotary_inertia`` the mass
matrix becomes nearly singular (give the rotary inertia with shear flexibility). The lowest
eigenvalues of the dense solver carry a relative round-off of about ``eps lam_max / lam_1``
(~1e-8 for 100 elements).

Plain numpy/scipy (DESIGN.md section 2). Complex-step safe (DESIGN.md section 4): every input may
carry an imaginary perturbation and every output carries ``h`` times its exact derivative; all
branches (element search, normalising node, sign) are decided on real parts.
"""

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from astpe_mdao.numerics.csmath import cs_abs, is_complex, real

# Four-point Gauss-Legendre rule on [0, 1]: exact for polynomials up to degree 7, so the element
# integrals of products of cubics (degree 6) are exact (Abramowitz and Stegun, Table 25.4).
_GX, _GW = np.polynomial.legendre.leggauss(4)
_GX = 0.5 * (_GX + 1.0)
_GW = 0.5 * _GW


def _shape_functions(xi, l, phi):
    """Element shape functions of ``w`` and of the rotation, and their x-derivatives.

    Interdependent interpolation of Friedman and Kosmatka (Computers & Structures 47(3), 1993,
    eqs. 17-18); with the shear parameter ``phi = 0`` they are the Hermite cubics of the
    Euler-Bernoulli element (Przemieniecki 1968, eq. 11.28) and the rotation is ``dw/dx``.

    Parameters
    ----------
    xi : array_like
        Local coordinate ``(x - x_a) / l`` in [0, 1].
    l, phi : array_like
        Element length [m] and shear parameter ``12 EI / (kappa G A l^2)`` [-], broadcast with
        ``xi``.

    Returns
    -------
    Nw, dNw, Npsi, dNpsi : ndarray
        Shape ``broadcast(xi, l, phi).shape + (4,)``: ``w = Nw . q``, ``dw/dx = dNw . q``,
        rotation ``= Npsi . q``, its x-derivative ``= dNpsi . q`` for the element DOFs
        ``q = [w_a, theta_a, w_b, theta_b]``.
    """
    xi, l, phi = np.broadcast_arrays(*(np.asarray(a) for a in (xi, l, phi)))
    c = 1.0 / (1.0 + phi)
    x2, x3 = xi * xi, xi * xi * xi
    Nw = np.stack(
        [
            c * (2 * x3 - 3 * x2 - phi * xi + 1 + phi),
            c * l * (x3 - (2 + phi / 2) * x2 + (1 + phi / 2) * xi),
            c * (-2 * x3 + 3 * x2 + phi * xi),
            c * l * (x3 - (1 - phi / 2) * x2 - (phi / 2) * xi),
        ],
        axis=-1,
    )
    dNw = np.stack(
        [
            c * (6 * x2 - 6 * xi - phi) / l,
            c * (3 * x2 - (4 + phi) * xi + 1 + phi / 2),
            c * (-6 * x2 + 6 * xi + phi) / l,
            c * (3 * x2 - (2 - phi) * xi - phi / 2),
        ],
        axis=-1,
    )
    Npsi = np.stack(
        [
            c * 6 * (x2 - xi) / l,
            c * (3 * x2 - (4 + phi) * xi + 1 + phi),
            -c * 6 * (x2 - xi) / l,
            c * (3 * x2 - (2 - phi) * xi),
        ],
        axis=-1,
    )
    dNpsi = np.stack(
        [
            c * 6 * (2 * xi - 1) / (l * l),
            c * (6 * xi - 4 - phi) / l,
            -c * 6 * (2 * xi - 1) / (l * l),
            c * (6 * xi - 2 + phi) / l,
        ],
        axis=-1,
    )
    return Nw, dNw, Npsi, dNpsi


def _element_array(name, value, n_el, positive=True, allow_zero=False):
    """Per-element array (a scalar is broadcast); ValueError on wrong length or sign."""
    a = np.asarray(value)
    if a.ndim == 0:
        a = np.full(n_el, a[()])
    if a.shape != (n_el,):
        raise ValueError(
            f"{name} must have one value per element (length {n_el} = len(x_nodes) - 1), "
            f"got shape {a.shape}"
        )
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be finite, got {a}")
    if positive:
        bad = real(a) < 0.0 if allow_zero else real(a) <= 0.0
        if np.any(bad):
            rel = ">= 0" if allow_zero else "> 0"
            raise ValueError(f"{name} must be {rel} on every element, got {a[bad]}")
    return a


def _check_nodes(x_nodes):
    x = np.asarray(x_nodes)
    if x.ndim != 1 or x.size < 2:
        raise ValueError(f"x_nodes must be a 1-D array of at least 2 stations, got shape {x.shape}")
    if not np.all(np.isfinite(x)):
        raise ValueError(f"x_nodes must be finite, got {x}")
    if np.any(np.diff(real(x)) <= 0.0):
        raise ValueError(f"x_nodes must be strictly increasing, got {real(x)}")
    return x


def _locate(x_nodes, x):
    """Element index and local coordinate of stations ``x`` (decided on real parts)."""
    xr = real(x_nodes)
    xs = np.asarray(x)
    lo, hi = xr[0], xr[-1]
    tol = 1e-12 * (hi - lo)
    off = (real(xs) < lo - tol) | (real(xs) > hi + tol)
    if np.any(off):
        raise ValueError(f"stations x must lie on the beam [{lo}, {hi}] m, got {real(xs)[off]}")
    e = np.clip(np.searchsorted(xr, real(xs), side="right") - 1, 0, xr.size - 2)
    l = x_nodes[e + 1] - x_nodes[e]
    return e, (xs - x_nodes[e]) / l, l


def _point_mass_list(point_masses, x_nodes):
    out = []
    for j, pm in enumerate(point_masses):
        if len(pm) not in (2, 3):
            raise ValueError(
                f"point_masses[{j}] must be (x, mass) or (x, mass, I_pitch), got {pm!r}"
            )
        xp, mp = pm[0], pm[1]
        ip = pm[2] if len(pm) == 3 else 0.0
        if not np.isfinite(xp) or not np.isfinite(mp) or not np.isfinite(ip):
            raise ValueError(f"point_masses[{j}] must be finite, got {pm!r}")
        if real(mp) < 0.0:
            raise ValueError(f"point_masses[{j}] mass must be >= 0 kg, got {mp}")
        if real(ip) < 0.0:
            raise ValueError(f"point_masses[{j}] I_pitch must be >= 0 kg m^2, got {ip}")
        if not real(x_nodes[0]) <= real(xp) <= real(x_nodes[-1]):
            raise ValueError(
                f"point_masses[{j}] x = {xp} m must lie on the beam "
                f"[{real(x_nodes[0])}, {real(x_nodes[-1])}] m"
            )
        out.append((xp, mp, ip))
    return out


def _shear_parameter(x, EI, shear_stiffness):
    l = np.diff(x)
    if shear_stiffness is None:
        return np.zeros(l.shape), None
    kga = _element_array("shear_stiffness", shear_stiffness, l.size)
    return 12.0 * EI / (kga * l * l), kga


def assemble(x_nodes, EI, m, point_masses=(), rotary_inertia=None, shear_stiffness=None):
    """Global stiffness and consistent mass matrices of the free-free beam.

    Parameters
    ----------
    x_nodes : array_like, shape (n_nodes,)
        Node stations along the body axis [m], strictly increasing.
    EI : array_like, shape (n_nodes - 1,)
        Bending stiffness of each element [N m^2], > 0 (a scalar is broadcast).
    m : array_like, shape (n_nodes - 1,)
        Mass per unit length of each element [kg/m], > 0 (a scalar is broadcast).
    point_masses : sequence of tuple
        ``(x, mass)`` or ``(x, mass, I_pitch)``: a concentrated mass [kg] at any station ``x``
        [m] on the beam, added consistently with the element shape functions at ``x``
        (``mass N_w N_w^T``), and its pitch inertia [kg m^2] on the rotation
        (``I_pitch N_theta N_theta^T``).
    rotary_inertia : array_like, shape (n_nodes - 1,), optional
        Rotary inertia per unit length ``rho I`` of each element [kg m] (Rayleigh / Timoshenko
        rotary inertia), >= 0; consistent matrix ``int rho I N_theta N_theta^T dx``.
    shear_stiffness : array_like, shape (n_nodes - 1,), optional
        Shear stiffness ``kappa G A`` of each element [N], > 0: Timoshenko elements with the
        interdependent interpolation of Friedman and Kosmatka (1993). None: Euler-Bernoulli
        Hermite cubic elements (Przemieniecki 1968, eqs. 11.29 and 11.42).

    Returns
    -------
    K, M : ndarray, shape (2 n_nodes, 2 n_nodes)
        Stiffness [N/m, N, N m] and mass [kg, kg m, kg m^2] matrices for the DOFs
        ``[w_0, theta_0, w_1, theta_1, ...]``, ``w`` up [m], ``theta`` the section rotation
        [rad] (``dw/dx`` for Euler-Bernoulli). Complex when any input is complex.

    Raises
    ------
    ValueError
        On non-increasing ``x_nodes``, wrong per-element lengths, ``EI`` or ``m`` <= 0, negative
        rotary inertia or point mass, or a point mass off the beam.

    Notes
    -----
    The element matrices are integrated with four-point Gauss-Legendre quadrature, exact for the
    cubic shape functions: ``K_e = int EI N_theta' N_theta'^T dx + kappa G A l gamma gamma^T``
    (``gamma = N_w' - N_theta``, constant on an IIE element) and
    ``M_e = int (m N_w N_w^T + rho I N_theta N_theta^T) dx``. They reproduce the closed forms of
    Przemieniecki (1968) and Friedman and Kosmatka (1993).
    """
    x = _check_nodes(x_nodes)
    n_nodes = x.size
    n_el = n_nodes - 1
    EI = _element_array("EI", EI, n_el)
    m = _element_array("m", m, n_el)
    rho_i = None
    if rotary_inertia is not None:
        rho_i = _element_array("rotary_inertia", rotary_inertia, n_el, allow_zero=True)
    phi, kga = _shear_parameter(x, EI, shear_stiffness)
    pms = _point_mass_list(point_masses, x)
    l = np.diff(x)

    # Shape functions at the Gauss points: arrays (n_el, n_gauss, 4).
    Nw, _, Npsi, dNpsi = _shape_functions(_GX[None, :], l[:, None], phi[:, None])
    wl = _GW[None, :] * l[:, None]
    Ke = np.einsum("eg,ega,egb->eab", wl * EI[:, None], dNpsi, dNpsi)
    if kga is not None:
        half = np.full(l.shape, -0.5)
        gam = (phi / (1.0 + phi))[:, None] * np.stack([-1.0 / l, half, 1.0 / l, half], axis=-1)
        Ke = Ke + (kga * l)[:, None, None] * gam[:, :, None] * gam[:, None, :]
    Me = np.einsum("eg,ega,egb->eab", wl * m[:, None], Nw, Nw)
    if rho_i is not None:
        Me = Me + np.einsum("eg,ega,egb->eab", wl * rho_i[:, None], Npsi, Npsi)

    dtype = np.result_type(Ke, Me, float)
    n_dof = 2 * n_nodes
    K = np.zeros((n_dof, n_dof), dtype=dtype)
    M = np.zeros((n_dof, n_dof), dtype=dtype)
    base = 2 * np.arange(n_el)
    # For fixed local (a, b) the global indices 2e + a are distinct over e: no repeated targets.
    for a in range(4):
        for b in range(4):
            K[base + a, base + b] += Ke[:, a, b]
            M[base + a, base + b] += Me[:, a, b]

    for xp, mp, ip in pms:
        e, xi, le = _locate(x, xp)
        nw, _, npsi, _ = _shape_functions(xi, le, phi[e])
        d = slice(2 * int(e), 2 * int(e) + 4)
        if np.iscomplexobj(nw) or is_complex(mp, ip):
            M = M.astype(complex)
        M[d, d] += mp * np.outer(nw, nw) + ip * np.outer(npsi, npsi)
    return K, M


def _orthonormalise(R, M):
    """M-orthonormal basis of the columns of ``R`` by Gram-Schmidt, non-conjugated arithmetic.

    Complex-step safe: ``x^T M y`` without conjugation, ``sqrt`` of a value with positive real
    part. The first column is only scaled, the later ones are made M-orthogonal to the earlier.
    """
    cols = []
    for j in range(R.shape[1]):
        v = R[:, j]
        for u in cols:
            v = v - (u @ (M @ v)) * u
        cols.append(v / np.sqrt(v @ (M @ v)))
    return np.stack(cols, axis=1)


def _clusters(lam, rtol=1e-8):
    """Groups of consecutive indices of (numerically) repeated eigenvalues."""
    scale = max(float(np.max(np.abs(lam))), np.finfo(float).tiny)
    groups, cur = [], [0]
    for i in range(1, lam.size):
        if lam[i] - lam[i - 1] <= rtol * max(abs(lam[i]), abs(lam[i - 1])) + 1e-12 * scale:
            cur.append(i)
        else:
            groups.append(cur)
            cur = [i]
    groups.append(cur)
    return groups


def generalized_eigh(K, M, n=None, rigid=None):
    """Eigenpairs of ``K phi = lam M phi`` with exact first-order complex-step sensitivities.

    The real symmetric problem ``Re K phi = lam Re M phi`` is solved with
    ``scipy.linalg.eigh`` (lowest ``n`` pairs with ``subset_by_index``). For complex ``K``, ``M``
    (complex step: ``K = K0 + i dK`` with ``dK = h dK/ds``) the imaginary parts of the results
    are the exact first-order perturbations (``scipy.linalg.eigh`` would treat complex input as
    Hermitian, which is wrong here):

    * simple eigenvalue: ``d lam = phi^T (dK - lam dM) phi``;
    * its eigenvector: Nelson's method (Nelson, AIAA J. 14(9), 1976): ``d phi = v + c phi``, where
      ``(K - lam M) v = -(dK - lam dM - d lam M) phi`` is solved with the component of largest
      ``|phi_k|`` fixed to zero (the singular row and column removed), and
      ``c = -phi^T M v - phi^T dM phi / 2`` keeps ``phi^T M phi = 1`` to first order.

    Repeated eigenvalues. Known rigid-body (null) vectors of ``K`` are separated first: pass them
    as ``rigid``; the lowest ``r = rigid.shape[1]`` eigenpairs are then returned as exact zeros
    with the M-orthonormalised (Gram-Schmidt) rigid vectors, complex-step exact through ``M``
    and ``rigid``, and the remaining pairs are computed in their M-orthogonal complement (Nelson's
    matrix ``K - lam M`` is then singular only along ``phi``). Any other cluster of repeated
    eigenvalues (relative separation < 1e-8) gets the degenerate first-order theory: the
    cluster's real basis is rotated to diagonalise ``Phi^T (dK - lam dM) Phi`` and its
    eigenvalues are the eigenvalue perturbations; the eigenvectors of such a cluster are returned
    with zero imaginary part (their derivative needs second-order information and is not unique
    when the perturbation does not split the cluster).

    Parameters
    ----------
    K, M : array_like, shape (N, N)
        Symmetric stiffness and (positive definite) mass matrices, real or complex.
    n : int, optional
        Number of lowest eigenpairs (including the rigid ones); all when None.
    rigid : array_like, shape (N, r), optional
        Exact null vectors of ``K`` for every perturbation (``K rigid = 0``), e.g. the heave and
        pitch vectors of a free-free beam.

    Returns
    -------
    lam : ndarray, shape (n,)
        Eigenvalues, ascending by real part.
    phi : ndarray, shape (N, n)
        Eigenvectors (columns), ``phi^T M phi = I`` (non-conjugated transpose).

    Raises
    ------
    ValueError
        On non-square or mismatched matrices, ``n`` out of range, or ``rigid`` not a null space
        of ``K``.
    """
    K, M = np.asarray(K), np.asarray(M)
    if K.ndim != 2 or K.shape[0] != K.shape[1] or M.shape != K.shape:
        raise ValueError(
            f"K and M must be square matrices of the same shape, got {K.shape} and {M.shape}"
        )
    N = K.shape[0]
    if n is None:
        n = N
    if int(n) != n or not 1 <= n <= N:
        raise ValueError(f"n must be an integer in [1, {N}], got {n}")
    n = int(n)
    r = 0
    if rigid is not None:
        rigid = np.asarray(rigid)
        if rigid.ndim != 2 or rigid.shape[0] != N or rigid.shape[1] > n:
            raise ValueError(f"rigid must have shape ({N}, r) with r <= n = {n}, got {rigid.shape}")
        r = rigid.shape[1]
    Kr, Mr = real(K), real(M)
    subset = None if n == N else (0, n - 1)
    lam, phi = scipy.linalg.eigh(Kr, Mr, subset_by_index=subset)
    cplx = is_complex(K, M) or (rigid is not None and is_complex(rigid))
    if r:
        scale = max(abs(lam[-1]), np.finfo(float).tiny)
        if np.any(np.abs(lam[:r]) > 1e-6 * scale) or np.any(
            np.abs(Kr @ real(rigid)) > 1e-8 * np.abs(Kr).max() * np.abs(real(rigid)).max()
        ):
            raise ValueError(
                f"rigid must span the null space of K: the lowest {r} eigenvalues are "
                f"{lam[:r]}, not zero (or M is nearly singular: Timoshenko elements much "
                f"shorter than the section depth need rotary_inertia)"
            )
        ro = _orthonormalise(rigid.astype(complex) if cplx else rigid.astype(float), M)
        lam[:r] = 0.0
    if not cplx:
        if r:
            phi[:, :r] = ro
        return lam, phi

    dK, dM = np.imag(K), np.imag(M)
    dlam = np.zeros(n)
    dphi = np.zeros((N, n))
    groups = _clusters(lam[r:]) if n > r else []
    simple = []
    for g in groups:
        idx = [r + i for i in g]
        if len(idx) == 1:
            simple.append(idx[0])
            continue
        P = phi[:, idx]
        lbar = np.mean(lam[idx])
        D = P.T @ ((dK - lbar * dM) @ P)
        w, U = scipy.linalg.eigh(0.5 * (D + D.T))
        phi[:, idx] = P @ U
        dlam[idx] = w
    if simple:
        s = np.array(simple)
        P = phi[:, s]
        ls = lam[s]
        dKP, dMP = dK @ P, dM @ P
        dlam[s] = np.einsum("ij,ij->j", P, dKP) - ls * np.einsum("ij,ij->j", P, dMP)
        F = -(dKP - ls * dMP - dlam[s] * (Mr @ P))
        k = np.argmax(np.abs(P), axis=0)
        v = np.empty_like(F)
        ii, jj = np.nonzero((Kr != 0.0) | (Mr != 0.0))
        bw = int(np.max(np.abs(ii - jj)))
        for j in range(s.size):
            A = Kr - ls[j] * Mr
            A[k[j], :] = 0.0
            A[:, k[j]] = 0.0
            A[k[j], k[j]] = 1.0
            f = F[:, j].copy()
            f[k[j]] = 0.0
            if 4 * bw < N:
                # Banded LU (LAPACK gbsv) of the banded K - lam M: O(N bw^2).
                ab = np.zeros((2 * bw + 1, N))
                for d in range(-bw, bw + 1):
                    ab[bw - d, max(d, 0) : N + min(d, 0)] = np.diagonal(A, d)
                v[:, j] = scipy.linalg.solve_banded((bw, bw), ab, f)
            else:
                v[:, j] = np.linalg.solve(A, f)
        c = -np.einsum("ij,ij->j", P, Mr @ v) - 0.5 * np.einsum("ij,ij->j", P, dMP)
        dphi[:, s] = v + c * P
    lam = lam + 1j * dlam
    phi = phi + 1j * dphi
    if r:
        lam[:r] = 0.0
        phi[:, :r] = ro
    return lam, phi


@dataclass
class BeamModes:
    """Free-free modes of the beam (all arrays complex when an input is complex).

    Attributes
    ----------
    omega : ndarray, shape (n_modes,)
        Elastic circular frequencies [rad/s], ascending (the rigid-body modes excluded).
    freq : ndarray, shape (n_modes,)
        ``omega / (2 pi)`` [Hz].
    shape : ndarray, shape (n_modes, n_nodes)
        Vertical deflection ``w`` (up) at the nodes, normalised to max ``|w|`` = 1 over the nodes
        (node chosen on real parts), signed so that ``w`` at the last node (tail) is > 0 [m per
        unit generalised coordinate].
    slope : ndarray, shape (n_modes, n_nodes)
        Rotation DOF of the same shapes (``dw/dx`` for Euler-Bernoulli elements; the section
        rotation for Timoshenko elements) [rad per unit generalised coordinate].
    gen_mass : ndarray, shape (n_modes,)
        Generalised mass ``phi^T M phi`` of ``shape`` / ``slope`` [kg].
    shape_mass_normalised, slope_mass_normalised : ndarray, shape (n_modes, n_nodes)
        The same modes scaled to ``phi^T M phi = 1`` [m/sqrt(kg), rad/sqrt(kg)], same sign.
    mass : scalar
        Total mass ``r_h^T M r_h`` [kg] with the heave vector ``r_h``.
    x_cg : scalar
        Centre of gravity ``r_h^T M r_p / mass`` [m], ``r_p`` the pitch vector about ``x = 0``.
    I_yy : scalar
        Pitch inertia about the cg ``r_p^T M r_p - mass x_cg^2`` [kg m^2] (includes rotary and
        point-mass pitch inertias).
    rigid_shapes : ndarray, shape (2, n_nodes)
        Heave (``w = 1``) and pitch about the cg (``w = x - x_cg``) deflections.
    x_nodes : ndarray, shape (n_nodes,)
        Node stations [m] (for :func:`shapes_at`).
    shear_parameter : ndarray, shape (n_nodes - 1,)
        Timoshenko shear parameter ``12 EI / (kappa G A l^2)`` per element (zero for
        Euler-Bernoulli), selects the interpolation in :func:`shapes_at`.
    """

    omega: np.ndarray
    freq: np.ndarray
    shape: np.ndarray
    slope: np.ndarray
    gen_mass: np.ndarray
    shape_mass_normalised: np.ndarray
    slope_mass_normalised: np.ndarray
    mass: object
    x_cg: object
    I_yy: object
    rigid_shapes: np.ndarray
    x_nodes: np.ndarray
    shear_parameter: np.ndarray


def rigid_body_vectors(x_nodes):
    """Heave and pitch (about ``x = 0``) vectors, shape (2 n_nodes, 2), of the DOFs of
    :func:`assemble`: heave ``w = 1, theta = 0``; pitch ``w = x, theta = 1``. Both are exact null
    vectors of the element stiffness (Euler-Bernoulli and Timoshenko: zero curvature and shear)."""
    x = np.asarray(x_nodes)
    R = np.zeros((2 * x.size, 2), dtype=np.result_type(x, float))
    R[0::2, 0] = 1.0
    R[0::2, 1] = x
    R[1::2, 1] = 1.0
    return R


def free_free_modes(
    x_nodes, EI, m, n_modes, point_masses=(), rotary_inertia=None, shear_stiffness=None
):
    """Elastic free-free modes and rigid-body mass properties of the beam.

    The stiffness and mass come from :func:`assemble` (arguments as there); the two rigid-body
    modes (heave and pitch, double eigenvalue zero) are separated first with their exact vectors
    (:func:`rigid_body_vectors`) and :func:`generalized_eigh` computes the lowest ``n_modes``
    elastic modes with complex-step-exact sensitivities.

    Parameters
    ----------
    x_nodes, EI, m, point_masses, rotary_inertia, shear_stiffness
        As in :func:`assemble`.
    n_modes : int
        Number of elastic modes, 1 <= n_modes <= 2 n_nodes - 2.

    Returns
    -------
    BeamModes

    Raises
    ------
    ValueError
        On bad arguments (see :func:`assemble`) or ``n_modes`` out of range.
    """
    K, M = assemble(x_nodes, EI, m, point_masses, rotary_inertia, shear_stiffness)
    x = np.asarray(x_nodes)
    n_nodes = x.size
    if isinstance(n_modes, bool) or int(n_modes) != n_modes or not 1 <= n_modes <= 2 * n_nodes - 2:
        raise ValueError(f"n_modes must be an integer in [1, {2 * n_nodes - 2}], got {n_modes}")
    n_modes = int(n_modes)
    R = rigid_body_vectors(x)
    lam, phi = generalized_eigh(K, M, n=n_modes + 2, rigid=R)
    lam, phi = lam[2:], phi[:, 2:]
    omega = np.sqrt(lam)
    w, th = phi[0::2].T, phi[1::2].T
    rows = np.arange(n_modes)
    k = np.argmax(np.abs(real(w)), axis=1)
    sgn = np.sign(real(w[:, -1]))
    sgn[sgn == 0.0] = 1.0
    w_mn, th_mn = sgn[:, None] * w, sgn[:, None] * th
    scale = 1.0 / cs_abs(w_mn[rows, k])
    shape, slope = scale[:, None] * w_mn, scale[:, None] * th_mn
    q = phi * (sgn * scale)[None, :]
    gen_mass = np.einsum("ij,ij->j", q, M @ q)
    MR = M @ R
    mass = R[:, 0] @ MR[:, 0]
    x_cg = (R[:, 0] @ MR[:, 1]) / mass
    I_yy = R[:, 1] @ MR[:, 1] - mass * x_cg * x_cg
    rigid_shapes = np.stack([np.ones(n_nodes) + 0.0 * x, x - x_cg])
    phi_s, _ = _shear_parameter(x, _element_array("EI", EI, n_nodes - 1), shear_stiffness)
    return BeamModes(
        omega=omega,
        freq=omega / (2.0 * np.pi),
        shape=shape,
        slope=slope,
        gen_mass=gen_mass,
        shape_mass_normalised=w_mn,
        slope_mass_normalised=th_mn,
        mass=mass,
        x_cg=x_cg,
        I_yy=I_yy,
        rigid_shapes=rigid_shapes,
        x_nodes=x,
        shear_parameter=phi_s,
    )


def shapes_at(modes, x, mass_normalised=False):
    """Mode shapes and rotations at arbitrary stations, interpolated with the element functions.

    The nodal ``(w, theta)`` of each mode are interpolated with the element shape functions used
    by :func:`assemble` (Hermite cubics; IIE functions for Timoshenko elements, Friedman and
    Kosmatka 1993), so the interpolated field is the finite-element solution itself.

    Parameters
    ----------
    modes : BeamModes
        From :func:`free_free_modes`.
    x : array_like
        Stations [m] on the beam (e.g. the aerodynamic panel stations), real or complex.
    mass_normalised : bool
        Interpolate the mass-normalised modes instead of the max-normalised ``shape``.

    Returns
    -------
    w, theta : ndarray, shape (n_modes,) + x.shape
        Deflection and rotation (``dw/dx`` for Euler-Bernoulli) at ``x``.

    Raises
    ------
    ValueError
        If a station lies off the beam.
    """
    xn = modes.x_nodes
    xs = np.asarray(x)
    e, xi, l = _locate(xn, xs)
    Nw, _, Npsi, _ = _shape_functions(xi, l, modes.shear_parameter[e])
    if mass_normalised:
        W, T = modes.shape_mass_normalised, modes.slope_mass_normalised
    else:
        W, T = modes.shape, modes.slope
    q = np.stack([W[:, e], T[:, e], W[:, e + 1], T[:, e + 1]], axis=-1)
    w = np.einsum("m...a,...a->m...", q, Nw)
    th = np.einsum("m...a,...a->m...", q, Npsi)
    return w, th
