"""The combustor component: outputs equal the physics package's solve; the study runs from its
case file. (Its complex-step partials through the solve are not yet checked here: see the open
item in the closing notes; a complex run of a very stiff solve can take a different, much longer
step sequence than the real one.)"""

import numpy as np
import openmdao.api as om
import pytest

from astpe_mdao.components.combustor import Combustor
from astpe_mdao.vehicle.combustor import CombustorSpec, run_combustor

SPEC = CombustorSpec(mechanism="jachimowski_h2air_9sp.yaml", fuel="H2", constant_length=0.2,
                     expanding_length=0.3, injector_x=0.02, mixing_length=0.2)


def test_outputs_equal_the_physics():
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("c", Combustor(spec=SPEC, n_out=11, rtol=1e-6), promotes=["*"])
    prob.setup()
    for k, v in dict(p_in=1e5, T_in=1200.0, M_in=2.5, phi=0.4, area_ratio=1.5).items():
        prob.set_val(k, v)
    prob.run_model()
    r = run_combustor(SPEC, 1e5, 1200.0, 2.5, 0.4, 1.5, rtol=1e-6, n_out=11)
    assert prob.get_val("T_exit")[0] == pytest.approx(r.exit["T"], rel=1e-12)
    assert prob.get_val("stream_thrust_exit")[0] == pytest.approx(r.exit["stream_thrust"],
                                                                  rel=1e-12)
    assert prob.get_val("combustion_efficiency")[0] == pytest.approx(0.9, abs=0.02)
    assert np.all(prob.get_val("M_profile") > 1.0)
    assert prob.get_val("ignition_x")[0] > 0.02
