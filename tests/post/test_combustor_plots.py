"""The combustor study's profiles: labelled axes with units, legends that match."""

import pytest

from astpe_mdao.post import combustor_plots


@pytest.mark.parametrize("name", ["combustor_jeta", "combustor_multiport"])
def test_combustor_profiles(case_run, figure_check, name):
    case, summary, _ = case_run(name)
    fig = figure_check(combustor_plots.combustor_profiles_figure(case, summary["values"]))
    assert any("mixing regions" in t.get_text() for t in fig.texts)
