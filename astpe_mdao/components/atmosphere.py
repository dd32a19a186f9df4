"""OpenMDAO boundary of the atmosphere: :class:`Atmosphere` (N2 name ``atmosphere``).

Thin wrapper of :func:`astpe_mdao.atmosphere.atmosphere` (USSA76 to 86 km, NRLMSISE-00 above):
declares the inputs and outputs with units and complex-step partials with a diagonal sparsity
(each node's state depends only on its own altitude), so one Jacobian costs ``num_nodes``
complex evaluations. Above 86 km the complex-step derivative is a finite difference of pymsis
(see :mod:`astpe_mdao.atmosphere.nrlmsise`).
"""

import numpy as np
import openmdao.api as om

from astpe_mdao.atmosphere import atmosphere
from astpe_mdao.atmosphere.nrlmsise import (
    DEFAULT_AP,
    DEFAULT_DATE,
    DEFAULT_F107,
    DEFAULT_F107A,
    DEFAULT_LAT,
    DEFAULT_LON,
)

_OUTPUTS = (
    ("p_inf", "p", "Pa", "freestream static pressure"),
    ("T_inf", "T", "K", "freestream static (kinetic) temperature"),
    ("rho_inf", "rho", "kg/m**3", "freestream density"),
    ("a_inf", "a", "m/s", "freestream speed of sound"),
    ("mu_inf", "mu", "Pa*s", "freestream dynamic viscosity (Sutherland)"),
)


class Atmosphere(om.ExplicitComponent):
    """Freestream atmospheric state at ``num_nodes`` geometric altitudes.

    Options
    -------
    num_nodes : int
        Number of altitudes (default 1).
    f107, f107a, ap : float
        Daily F10.7, 81-day mean F10.7 [sfu] and daily Ap for NRLMSISE-00 above 86 km
        (defaults 150, 150, 4).
    date : str
        UT date and time, ISO 8601 (default ``"2000-03-20T12:00"``).
    lat, lon : float
        Geodetic latitude and longitude [deg] (defaults 45, 0).
    """

    def initialize(self):
        """Declare the options."""
        self.options.declare("num_nodes", default=1, types=int, lower=1,
                             desc="number of altitude nodes")
        self.options.declare("f107", default=DEFAULT_F107, types=(int, float),
                             desc="daily F10.7 of the previous day [sfu] (MSIS, above 86 km)")
        self.options.declare("f107a", default=DEFAULT_F107A, types=(int, float),
                             desc="81-day centred mean F10.7 [sfu] (MSIS, above 86 km)")
        self.options.declare("ap", default=DEFAULT_AP, types=(int, float),
                             desc="daily Ap index (MSIS, above 86 km)")
        self.options.declare("date", default=DEFAULT_DATE, types=(str, np.datetime64),
                             desc="UT date and time, ISO 8601 (MSIS, above 86 km)")
        self.options.declare("lat", default=DEFAULT_LAT, types=(int, float),
                             desc="geodetic latitude [deg] (MSIS, above 86 km)")
        self.options.declare("lon", default=DEFAULT_LON, types=(int, float),
                             desc="longitude [deg east] (MSIS, above 86 km)")

    def setup(self):
        """Declare inputs, outputs and diagonal complex-step partials."""
        n = self.options["num_nodes"]
        self.add_input("altitude", val=np.zeros(n), units="m",
                       desc="geometric altitude above sea level (-5 to 1000 km)")
        for name, _, units, desc in _OUTPUTS:
            self.add_output(name, val=np.ones(n), units=units, desc=desc)
        ar = np.arange(n)
        for name, *_ in _OUTPUTS:
            self.declare_partials(name, "altitude", rows=ar, cols=ar, method="cs")

    def compute(self, inputs, outputs):
        """Evaluate the atmosphere (raises ``AtmosphereRangeError`` outside -5 to 1000 km)."""
        opt = self.options
        state = atmosphere(inputs["altitude"], f107=opt["f107"], f107a=opt["f107a"],
                           ap=opt["ap"], date=opt["date"], lat=opt["lat"], lon=opt["lon"])
        for name, field, *_ in _OUTPUTS:
            outputs[name] = getattr(state, field)
