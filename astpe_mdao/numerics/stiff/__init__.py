"""Linearly implicit (Rosenbrock) integrator for stiff ODEs, complex-step safe."""

from astpe_mdao.numerics.stiff.ivp import TABLEAUX, RosenbrockTableau, StiffResult, solve_stiff

__all__ = ["TABLEAUX", "RosenbrockTableau", "StiffResult", "solve_stiff"]
