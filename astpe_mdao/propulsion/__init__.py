"""Propulsion physics of UCDA (AIAA 2010-1122 section II.A): the multi-ramp inlet (``inlet``), the
quasi-one-dimensional reacting combustor (``combustor``, its compiled kernels
``combustor_kernels`` and the fuel-mixing profiles ``mixing``) and the method-of-characteristics
nozzles (``nozzle``). Plain numpy, complex-step safe, no OpenMDAO; imports nothing from the
airframe modules of :mod:`astpe_mdao.vehicle`."""
