"""What the SEM components share: their options, the SEM design-variable inputs, and the
geometry cache.

Every SEM component (:mod:`astpe_mdao.components.ucda`, :mod:`astpe_mdao.components.engine`)
takes the SEM's geometric design variables as inputs (one per :class:`SEMParams` field, with the
units of :data:`astpe_mdao.vehicle.geometry.BOUNDS`) and rebuilds the geometry inside
``compute``, so that the complex step runs through the whole chain (DESIGN.md section 4).
:class:`SEMComponent` holds the geometry built from the last exact input values (imaginary parts
included), so that flight-condition sweeps, trim iterations and the complex-step columns of the
non-geometric inputs do not rebuild it.
"""

import numpy as np
import openmdao.api as om

from astpe_mdao.vehicle.geometry import BOUNDS, SEMParams, build_geometry

#: The options the SEM components and the UCDA group share: name -> keyword arguments of
#: ``OptionsDictionary.declare``. A component may change a default (``declare_sem_options``).
SEM_OPTIONS = {
    "n_ramps": {"types": int, "default": 2, "lower": 1, "desc": "inlet ramps"},
    "n_nodes": {"types": int, "default": 21, "lower": 3, "desc": "structural nodes"},
    "n_modes": {"types": int, "default": 0, "lower": 0, "desc": "elastic modes"},
    "gamma": {"types": float, "default": 1.4, "desc": "air ratio of specific heats"},
    "T_wall": {"types": float, "default": 300.0, "desc": "wall temperature, K"},
    "transition": {"types": float, "default": 250.0, "desc": "transition Re_theta/M_e"},
}


def declare_sem_options(options, *names, **defaults):
    """Declare the shared options ``names`` (keys of :data:`SEM_OPTIONS`) on ``options``.

    Parameters
    ----------
    options : openmdao.utils.options_dictionary.OptionsDictionary
        The component's or group's options.
    *names : str
        Options to declare, in order.
    **defaults
        Defaults that differ from :data:`SEM_OPTIONS` (e.g. ``T_wall=1000.0``); each must name
        one of ``names``.
    """
    unknown = set(defaults) - set(names)
    if unknown:
        raise ValueError(f"defaults for options not declared: {sorted(unknown)}")
    for name in names:
        kw = dict(SEM_OPTIONS[name])
        if name in defaults:
            kw["default"] = defaults[name]
        options.declare(name, **kw)


def add_sem_inputs(comp, n_ramps):
    """Declare one input per SEM design variable on ``comp`` (defaults: mid-range).

    Parameters
    ----------
    comp : openmdao.api.ExplicitComponent
        The component, inside its ``setup``.
    n_ramps : int
        Inlet ramps (the length of ``ramp_angles``, default 4 deg each).
    """
    for name in SEMParams.names():
        lo, hi, units, desc = BOUNDS[name]
        if name == "ramp_angles":
            comp.add_input(name, np.full(n_ramps, np.radians(4.0)), units=units, desc=desc)
        else:
            comp.add_input(name, 0.5 * (lo + hi), units=units, desc=desc)


def sem_from_inputs(inputs):
    """:class:`SEMParams` from the component inputs (scalars unwrapped).

    Parameters
    ----------
    inputs : openmdao.vectors.vector.Vector or dict
        The inputs of a component declared by :func:`add_sem_inputs`.

    Returns
    -------
    SEMParams
    """
    kw = {}
    for name in SEMParams.names():
        v = inputs[name]
        kw[name] = v if name == "ramp_angles" else v[0]
    return SEMParams(**kw)


def sem_key(inputs):
    """Bytes of the exact SEM input values (imaginary parts included): the geometry cache key."""
    return b"".join(np.asarray(inputs[n]).tobytes() for n in SEMParams.names())


class SEMComponent(om.ExplicitComponent):
    """An explicit component with the SEM inputs whose geometry is cached on their exact values.

    Subclasses declare the options they use with :func:`declare_sem_options` (``gamma`` is
    required by :meth:`sem_geometry`) and the inputs with :func:`add_sem_inputs`.
    """

    def sem_geometry(self, inputs):
        """The :class:`~astpe_mdao.vehicle.geometry.SEMGeometry` of the current SEM inputs.

        Rebuilt only when a geometric input changes (real or imaginary part), so that the
        complex-step columns of the other inputs reuse it.
        """
        key = sem_key(inputs)
        cache = getattr(self, "_sem_cache", None)
        if cache is None or cache[0] != key:
            cache = (key, build_geometry(sem_from_inputs(inputs), gamma=self.options["gamma"]))
            self._sem_cache = cache
        return cache[1]
