"""Atmosphere models: US Standard Atmosphere 1976 to 86 km, NRLMSISE-00 (pymsis) above.

Plain numpy, no OpenMDAO (DESIGN.md section 2); complex-step safe (DESIGN.md section 4). See
:mod:`astpe_mdao.atmosphere.us76` and :mod:`astpe_mdao.atmosphere.nrlmsise` for the sources and
the 86 km hand-off.
"""

from astpe_mdao.atmosphere.nrlmsise import atmosphere, msis00
from astpe_mdao.atmosphere.us76 import (
    AtmosphereState,
    geometric_altitude,
    geopotential_altitude,
    us76,
)

__all__ = [
    "AtmosphereState",
    "atmosphere",
    "geometric_altitude",
    "geopotential_altitude",
    "msis00",
    "us76",
]
