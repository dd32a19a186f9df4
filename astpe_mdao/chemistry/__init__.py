"""Chemistry: Cantera YAML mechanisms evaluated in plain numpy (complex-step safe).

:func:`~astpe_mdao.chemistry.mechanism.load_mechanism` parses a mechanism once with Cantera into
a :class:`~astpe_mdao.chemistry.mechanism.Mechanism` of numpy arrays;
:mod:`~astpe_mdao.chemistry.thermo` (NASA-7) and :mod:`~astpe_mdao.chemistry.kinetics` (rates,
production rates and their analytic Jacobian) evaluate it without Cantera.
"""

from astpe_mdao.chemistry.kinetics import (
    C_MIN,
    concentrations_TPY,
    equilibrium_constants,
    forward_rate_constants,
    jacobian,
    mass_source,
    mass_source_jacobian,
    net_production_rates,
    rates_of_progress,
    regularized_power,
    reverse_rate_constants,
)
from astpe_mdao.chemistry.mechanism import (
    GAS_CONSTANT,
    P_STANDARD,
    Mechanism,
    MechanismError,
    load_mechanism,
    mechanism_error_reason,
    mechanism_from_solution,
)
from astpe_mdao.chemistry.thermo import (
    concentrations,
    cp_mass,
    cp_mole,
    cp_R,
    density,
    g_RT,
    h_mass,
    h_mole,
    h_RT,
    mean_molecular_weight,
    mole_fractions,
    s_R,
)

__all__ = [
    "C_MIN",
    "GAS_CONSTANT",
    "P_STANDARD",
    "Mechanism",
    "MechanismError",
    "concentrations",
    "concentrations_TPY",
    "cp_R",
    "cp_mass",
    "cp_mole",
    "density",
    "equilibrium_constants",
    "forward_rate_constants",
    "g_RT",
    "h_RT",
    "h_mass",
    "h_mole",
    "jacobian",
    "load_mechanism",
    "mass_source",
    "mass_source_jacobian",
    "mean_molecular_weight",
    "mechanism_error_reason",
    "mechanism_from_solution",
    "mole_fractions",
    "net_production_rates",
    "rates_of_progress",
    "regularized_power",
    "reverse_rate_constants",
    "s_R",
]
