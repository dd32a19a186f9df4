"""astpe-mdao: Aero-Servo-Thermo-Propulso-Elastic design of scramjet-powered vehicles.

Implements the ASTPE methodology of Starkey, Liu, Chen et al., AIAA 2010-1122, as an OpenMDAO
workflow. See ``README.md`` and ``docs/`` for the layers and the case-file format.
"""

__version__ = "0.1.0"
