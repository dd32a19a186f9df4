"""History and DOE figures of a recorder database (astpe_mdao.post.report), on a small problem."""

import numpy as np
import openmdao.api as om
import pytest

from astpe_mdao.post import report


def _problem(path, driver):
    prob = om.Problem(reports=False)
    ivc = prob.model.add_subsystem("ivc", om.IndepVarComp(), promotes=["*"])
    ivc.add_output("alpha", 0.05, units="rad")  # the design variables are outputs, as in astpe
    ivc.add_output("mach", 6.0)
    prob.model.add_subsystem(
        "c",
        om.ExecComp(["F = 1000.0 * sin(alpha) * mach**2", "dF = 1e-13 * mach",
                     "T = 300.0 + 10.0 * mach + 100.0 * alpha"],
                    F={"units": "N"}, dF={"units": "N"}, T={"units": "K"},
                    alpha={"units": "rad"}),
        promotes=["*"])
    prob.model.add_design_var("alpha", lower=np.radians(-2.0), upper=np.radians(6.0))
    prob.model.add_design_var("mach", lower=5.0, upper=9.0)
    prob.driver = driver
    if not isinstance(driver, om.DOEDriver):
        prob.model.add_objective("F", ref=1000.0)
        prob.model.add_constraint("T", lower=320.0)
    prob.driver.recording_options["includes"] = ["*"]  # as astpe_mdao.problem records
    prob.driver.add_recorder(om.SqliteRecorder(str(path)))
    prob.setup()
    prob.run_driver()
    prob.cleanup()
    return om.CaseReader(str(path))


@pytest.fixture(scope="module")
def doe(tmp_path_factory):
    return _problem(tmp_path_factory.mktemp("doe") / "doe.sql",
                    om.DOEDriver(om.ListGenerator(
                        [[("alpha", np.radians(a)), ("mach", m)] for m in (5.0, 7.0, 9.0)
                         for a in (-2.0, 2.0, 6.0)])))


@pytest.fixture(scope="module")
def opt(tmp_path_factory):
    return _problem(tmp_path_factory.mktemp("opt") / "opt.sql",
                    om.ScipyOptimizeDriver(optimizer="SLSQP", maxiter=20))


def test_doe_figure_in_degrees_without_round_off_panels(doe, figure_check):
    fig, noise = report.doe_figure(doe)
    figure_check(fig)
    assert noise == ["dF"]
    ylabels = [ax.get_ylabel() for ax in fig.axes if ax.get_visible()]
    assert not any(lbl.startswith("dF") for lbl in ylabels)
    assert "dF vary at round-off level only" in fig.get_suptitle()
    levels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert levels == ["mach = 5", "mach = 7", "mach = 9"]
    assert {ax.get_xlabel() for ax in fig.axes if ax.get_visible()} == {"alpha [deg]"}


def test_doe_legend_of_an_angle_factor_in_degrees():
    assert report._level_text("alpha", np.radians(2.0), "rad") == "alpha = 2 deg"
    assert report._level_text("mach", 7.0, "unitless") == "mach = 7"
    assert report._level_text("x", 0.5, "m") == "x = 0.5 m"


def test_round_off_criterion():
    y = 1e-12 * np.array([1.0, -2.0, 0.5])
    assert report.is_round_off(y, scale=3000.0)
    assert not report.is_round_off(y)  # no other response in its unit: its own scale only
    assert report.is_round_off(3000.0 + 1e-9 * np.array([0.0, 1.0]))
    assert not report.is_round_off(3000.0 + 1e-3 * np.array([0.0, 1.0]))


@pytest.mark.parametrize("group", ["design_variables", "responses"])
def test_history_one_panel_per_variable(opt, figure_check, group):
    fig = figure_check(report.history_figure(opt, group))
    panels = [ax for ax in fig.axes if ax.get_visible()]
    assert len(panels) == 2
    units = [ax.get_ylabel().rsplit("[", 1)[1] for ax in panels]
    assert units == (["deg]", "-]"] if group == "design_variables" else ["N]", "K]"])
    if group == "responses":
        bound = [ln for ln in panels[1].lines if ln.get_label() == "lower bound"]
        assert bound and bound[0].get_ydata()[0] == pytest.approx(320.0)


def test_history_plots_writes_the_files(opt, doe, tmp_path):
    assert [p.name for p in report.history_plots(opt, tmp_path)] == [
        "history_design_variables.png", "history_responses.png"]
    assert [p.name for p in report.history_plots(doe, tmp_path)] == ["doe_responses.png"]
