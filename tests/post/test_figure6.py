"""The Figure 6 comparison writes its table and plot, and obeys the exact VWA identity."""

import numpy as np
import pytest

from astpe_mdao.gasdynamics import theta_from_beta
from astpe_mdao.post import figure6


def test_sweep_identity_and_files(tmp_path, monkeypatch, figure_check):
    rows, oc = figure6.sweep(machs=[6.0, 8.0, 10.0], alphas_deg=[0.0, 4.0])
    cot = 1.0 / np.tan(theta_from_beta(8.0, figure6.BETA))
    # VWA with m = n at alpha = 0: L/D = cot(theta) whatever the Mach number.
    for kind, _, vwa, _ in rows:
        if kind == "mach":
            assert vwa == pytest.approx(cot, rel=1e-10)
    # The osculating-cone L/D at the design point is close to its exact design-flow value.
    design = [r for r in rows if r[0] == "mach" and r[1] == 8.0][0]
    assert design[3] == pytest.approx(oc.lift_to_drag, rel=0.03)
    figure_check(figure6.figure(rows, oc))
    monkeypatch.setattr(figure6, "sweep", lambda: (rows, oc))
    png, csv = figure6.write(tmp_path)
    assert png.stat().st_size > 10_000
    lines = csv.read_text().splitlines()
    assert lines[0].startswith("sweep,x,")
    assert len(lines) == 1 + len(rows)
