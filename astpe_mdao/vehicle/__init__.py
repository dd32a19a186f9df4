"""Vehicle physics of UCDA (AIAA 2010-1122 section II.A): geometry, inlet, and later the forebody,
combustor and nozzle. Plain numpy, complex-step safe, no OpenMDAO."""
