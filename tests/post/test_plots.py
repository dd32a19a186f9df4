"""The inlet figures (astpe_mdao.post.plots): labelled axes with units, legends that match."""

import pytest

from astpe_mdao.post import plots


@pytest.fixture(scope="module")
def inlet(case_run):
    case, summary, _ = case_run("inlet_mach7")
    return case, summary["values"]


def test_inlet_flowpath(inlet, figure_check, tmp_path):
    case, values = inlet
    fig = figure_check(plots.inlet_flowpath_figure(case, values))
    labels = {t.get_text() for t in fig.axes[0].get_legend().get_texts()}
    assert {"ramp shocks", "cowl", "cowl lip"} <= labels
    out = tmp_path / "flowpath.png"
    assert plots.inlet_flowpath(case, values, out) == out and out.stat().st_size > 10_000


def test_inlet_off_design(inlet, figure_check):
    case, values = inlet
    fig = figure_check(plots.inlet_off_design_figure(case, values))
    assert len([ax for ax in fig.axes if ax.get_visible()]) == 4
    assert len(fig.legends) == 1
