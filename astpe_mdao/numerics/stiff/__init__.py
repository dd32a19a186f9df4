"""Linearly implicit (Rosenbrock) integrator for stiff ODEs, complex-step safe.

Finite-rate chemistry in the quasi-one-dimensional combustor (issue 4) is stiff (chemical time
scales of 1e-9 s against flow times of 1e-4 s), the states are small (10-20 unknowns) and the
whole march must carry a complex-step perturbation. :func:`solve_stiff` is written for exactly that.

Method
------
A Rosenbrock method in the form of Hairer and Wanner, *Solving Ordinary Differential Equations
II*, 2nd ed., Springer 1996, section IV.7, eq. (7.4') (the "C-form" without matrix-vector products
with the Jacobian), as implemented in their code RODAS and in KPP (Sandu et al., below)::

    G       = I / (h gamma) - J(t_n, y_n)
    G k_i   = f(t_n + alpha_i h, y_n + sum_j a_ij k_j) + sum_j (c_ij / h) k_j + h gamma_i f_t
    y_n+1   = y_n + sum_i m_i k_i,        err = sum_i e_i k_i

Why Rosenbrock rather than BDF with Newton: no nonlinear iteration, so (i) one LU of ``G`` per step
and no convergence test to fail, (ii) the discrete solution is an explicit, analytic function of
``y0`` and the parameters for a given step sequence, so complex arithmetic delivers the *exact*
derivative of the discrete solution (a Newton solve would carry a derivative accurate only to its
iteration tolerance), (iii) RODAS is L-stable and stiffly accurate, which is what chemistry with
fast-equilibrating radicals needs. The analytic Jacobian is required (Rosenbrock
methods lose order with an inexact one).

Tableau: RODAS (``method="rodas4"``), 6 stages, order 4 with an embedded order-3 error estimate,
stiffly accurate and L-stable, with a stiffly-consistent dense output of order 3: Hairer and
Wanner (1996), section VI.4, coefficients of their Fortran code ``rodas.f``, METH=1 (the same
values appear in KPP's ``Rodas4`` and in OrdinaryDiffEq.jl). Stiffly accurate means
y_n+1 = (argument of stage 6) + k_6 and err = k_6, which the implementation exploits. Measured
against the third-order 4-stage RODAS3 of Sandu et al. (Atmos. Environ. 31(20), 1997) on
Robertson's problem and a 10-species stiff chain at rtol 1e-5..1e-9, RODAS4 needed 2.5-4x fewer
steps and fewer f evaluations, so it is the only method offered.

Non-autonomous problems need f_t = df/dt. Pass ``dfdt(t, y)``; or ``autonomous=True`` when f does
not depend on t; otherwise f_t is a one-sided difference in t with step
sqrt(eps) max(|t|, t_end - t0) (as KPP's ``ros_FunTimeDerivative``; backward near t_end, so f is
never evaluated outside t_span), which costs one extra f per step and is complex-safe (the
difference of two complex evaluations at real times) but not exact: it rounds the imaginary part
of f_t to ~sqrt(eps) relative, differently for every complex step h, which made the complex-step
derivatives of the combustor depend on h by 1e-10. A complex-step caller should pass an exact
``dfdt`` (the combustor does).

Step-size control: error norm ``sqrt(mean((err / (atol + rtol max(|y_n|, |y_n+1|)))**2))``, factor
``0.9 err**(-1/q)`` (q = embedded order + 1) bounded to [0.2, 6], with the predictive controller of
Gustafsson (HW II section IV.8, as in ``rodas.f``); no increase after a rejection.

Complex step
------------
When ``y0`` (or ``fun``/``jac`` through a closure) is complex, every stage is computed in complex
arithmetic (complex LU), but *every decision* -- error norm, step size, acceptance, event sign
changes, root finding -- uses real parts only, and the step size is a real float. The imaginary
part of the result is therefore the exact derivative of the discrete solution for the step
sequence taken (frozen, as it should be: the step-size controller is not part of the model). The
real parts equal the real run's up to rounding: complex LAPACK/BLAS kernels round differently
from the real ones, and the cancellation inside the error estimate (err ~ rtol |y|) amplifies
that to ~1e-8 relative in the step sizes (measured on Robertson's problem: the same accepted and
rejected steps, t within 3e-8 relative). Central differences of the real solver differ from the
complex step by the effect of the step sequence moving with the parameter, of the order of the
local error tolerance divided by the difference step (see the tests).

Dense output and events
-----------------------
Between step points the solution is RODAS's dense output (above), built from the stages, so it
stays accurate for stiff components (a cubic Hermite interpolant through f_n, f_n+1 is not: h f
amplifies the error of a stiff component by h |lambda|; on Robertson's problem it gave 1e-7
relative errors in y2 at rtol 1e-11). ``t_eval`` points (which may be complex, e.g. a duct length
carrying a perturbation) are evaluated on it in complex arithmetic; at a complex end time
``t_end`` the state is ``y(Re t_end) + f (t_end - Re t_end)``, the exact first-order sensitivity.

An event ``g(t, y)`` (scalar) is detected by a sign change of Re g at step points and located by
the Illinois (modified regula falsi) iteration on Re g(t, y_interp(t)) to a few ulps of t. The
complex-step derivative of the location follows from the implicit-function theorem applied to
g(t_e, y_interp(t_e; p); p) = 0: with g_c = g(t*, y_interp(t*)) evaluated in complex arithmetic at
the real root t* and g' = d Re g / dt along the interpolant (central difference of width 1e-6 h),
``t_e = t* - i Im(g_c) / g'``; the event state is then the interpolant evaluated at the complex
t_e, which adds the dy/dt dt_e term automatically.

Linear algebra uses LAPACK ``getrf``/``getrs`` through ``scipy.linalg.lapack`` (real or complex
double). This is plain (complex) arithmetic, so it carries the perturbation exactly; numpy offers
no reusable LU, and ``numpy.linalg.solve`` per stage is ~5x slower for these sizes.

Layout
------
Split as ``scipy.integrate._ivp`` is (one module per concern, each function or class short):

* :mod:`.ivp` -- :func:`solve_stiff`, the driver: argument checks, the outer loop over accepted
  steps and the output (step points or ``t_eval``), and :class:`StiffResult`;
* :mod:`.rosenbrock` -- :class:`~.rosenbrock.RosenbrockStepper`, one object per solve holding
  the tableau's arrays and the stage buffers: derivative information at a step point, the step
  attempt (LU, stages, error estimate, or the caller's compiled ``attempt``) and step-size
  control until a step is accepted;
* :mod:`.events` -- :class:`~.events.EventLocator`: sign changes of the event functions at
  step points, their location by the Illinois iteration on the dense output, and the
  implicit-function correction of a complex run;
* :mod:`.dense` -- :func:`~.dense.dense_output`, RODAS's interpolant on one step;
* :mod:`.common` -- the starting step (HW I, II.4) and machine constants;
* :mod:`.tableau` -- :class:`RosenbrockTableau` and the RODAS4 coefficients (``TABLEAUX``).

The stepper and the event locator are built once per solve and reuse their buffers, so the
split adds a few method calls per step and no per-step objects; the arithmetic is the same
operations in the same order as the single function it replaced (bit-identical results).
"""

from astpe_mdao.numerics.stiff.ivp import StiffResult, solve_stiff
from astpe_mdao.numerics.stiff.tableau import TABLEAUX, RosenbrockTableau

__all__ = ["TABLEAUX", "RosenbrockTableau", "StiffResult", "solve_stiff"]
