"""OpenMDAO components: the boundary between the physics packages and OpenMDAO."""
