"""Airframe physics of UCDA (AIAA 2010-1122 section II.A): the scramjet-engine-module geometry
(``geometry``), the waverider forebodies (``waverider``), the external aerodynamics
(``shock_expansion``, ``viscous``, ``aero``) and the flowpath assembly (``flowpath``) that joins
them to the inlet, combustor and nozzle of :mod:`astpe_mdao.propulsion`. Plain numpy,
complex-step safe, no OpenMDAO."""
