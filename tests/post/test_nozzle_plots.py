"""Figure 12-style contour plots of the symmetric MOC nozzles (astpe_mdao.post.nozzle_plots)."""

import pytest

from astpe_mdao.post.nozzle_plots import nozzle_pressure_contours, nozzle_pressure_figure
from astpe_mdao.propulsion.nozzle.moc import minimum_length_nozzle


@pytest.mark.parametrize("radius", [None, 1.0])
def test_minimum_length_nozzle_contours(tmp_path, radius, figure_check):
    r = minimum_length_nozzle(2.5, n=16, throat_radius=radius)
    figure_check(nozzle_pressure_figure(r))
    out = tmp_path / "mln.png"
    assert nozzle_pressure_contours(r, out) == out
    assert out.stat().st_size > 5000
