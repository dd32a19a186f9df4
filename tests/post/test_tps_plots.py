"""Figures 19-20 of the TPS study: labelled axes with units, legends that match."""

import pytest

from astpe_mdao.post import tps_plots


@pytest.fixture(scope="module")
def tps(case_run):
    case, summary, _ = case_run("tps_demo")
    opt = summary["tps_optimisation"]
    assert opt["status"] == "ok"
    return case, summary["values"], opt


def test_thickness(tps, figure_check):
    case, values, opt = tps
    figure_check(tps_plots.thickness_figure(case, values, opt))


def test_thickness_without_optimisation(tps, figure_check):
    case, values, _ = tps
    fig = figure_check(tps_plots.thickness_figure(case, values, None))
    assert [t.get_text() for t in fig.axes[0].get_legend().get_texts()] == [
        "size to limit (uniform per patch)"]


def test_history(tps, figure_check):
    case, _, opt = tps
    figure_check(tps_plots.history_figure(case, opt))
