"""Figures 21-23 of the beam study: labelled axes with units, legends that match."""

import pytest

from astpe_mdao.post import beam_plots


@pytest.fixture(scope="module")
def beam(case_run):
    case, summary, _ = case_run("beam_sem")
    return case, summary["values"]


@pytest.mark.parametrize("fun", ["distributions", "frequencies", "mode_shapes"])
def test_beam_figures(beam, figure_check, fun):
    case, values = beam
    figure_check(getattr(beam_plots, f"{fun}_figure")(case, values))


def test_mode_shape_legend_names_every_mode(beam, figure_check):
    case, values = beam
    fig = figure_check(beam_plots.mode_shapes_figure(case, values))
    n = len(fig.axes[0].lines) - 1  # less the zero line
    assert [t.get_text() for t in fig.axes[0].get_legend().get_texts()] == [
        f"mode {k + 1}" for k in range(n)]
