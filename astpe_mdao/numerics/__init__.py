"""General numerical algorithms of astpe-mdao: plain numpy, no OpenMDAO, complex-step safe.

* :mod:`astpe_mdao.numerics.csmath` -- complex-step-safe elementary functions (branches decided
  on real parts, values computed on the complex ones) and a complex-safe scalar root finder;
* :mod:`astpe_mdao.numerics.stiff` -- the linearly implicit Rosenbrock (RODAS4) integrator for
  stiff ODEs that carries a complex-step perturbation exactly (used by the combustor march and
  the constant-pressure reactor).
"""
