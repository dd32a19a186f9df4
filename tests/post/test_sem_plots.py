"""The SEM airframe figures (astpe_mdao.post.sem_plots): planform and surface pressure."""

import pytest

from astpe_mdao.post import sem_plots


@pytest.fixture(scope="module")
def sem_aero(case_run):
    case, summary, _ = case_run("sem_aero")
    return case, summary["values"]


def test_planform(sem_aero, figure_check):
    figure_check(sem_plots.sem_planform_figure(*sem_aero))


def test_surface_pressure_legend_names_every_surface(sem_aero, figure_check):
    fig = figure_check(sem_plots.surface_pressure_figure(*sem_aero))
    texts = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    for surface in ("lower surface, engine module", "lower surface, outboard", "upper surface"):
        assert any(t.startswith(surface) for t in texts), surface
    assert any("keel strip" in t for t in texts)
