"""The shared figure checks of conftest.py fail on the faults they are meant to catch."""

import matplotlib.pyplot as plt
import pytest


def _fig():
    fig, ax = plt.subplots()
    ax.set_xlabel("x [m]")
    ax.set_ylabel("p [Pa]")
    return fig, ax


def test_a_clean_figure_passes(figure_check):
    fig, ax = _fig()
    ax.plot([0, 1], [0, 1], "k-", label="a")
    ax.plot([0, 1], [1, 0], "r--", label="b")
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0))
    figure_check(fig)


@pytest.mark.parametrize("fault, message", [
    ("no unit", r"has no \[unit\]"),
    ("no label", "has no label"),
    ("not in legend", "is in no legend"),
    ("same style", "share one style"),
    ("covers data", "covers data"),
])
def test_a_faulty_figure_fails(figure_check, fault, message):
    fig, ax = _fig()
    ax.plot([0, 1], [0, 1], "k-", label="a")
    second = ax.plot([0, 1], [1, 0], "r--", label="b")[0]
    if fault == "no unit":
        ax.set_ylabel("pressure")
    if fault == "no label":
        ax.set_xlabel("")
    if fault == "same style":
        second.set_color("k")
        second.set_linestyle("-")
    if fault == "covers data":
        ax.plot([0.02], [0.98], "bo", label="corner point")
        ax.legend(loc="upper left")
    else:
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0))
    if fault == "not in legend":  # drawn after the legend was made
        ax.plot([0, 1], [0.5, 0.5], "b:", label="c")
    with pytest.raises(AssertionError, match=message):
        figure_check(fig)
