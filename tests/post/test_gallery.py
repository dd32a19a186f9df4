"""The committed gallery (docs/figures) is the one astpe_mdao.post.gallery lists and writes."""

from pathlib import Path

import pytest

from astpe_mdao.post import gallery

ROOT = Path(__file__).resolve().parents[2]
FIGURES = ROOT / "docs" / "figures"


def test_every_listed_figure_is_committed_and_nothing_else():
    listed = {f"{case}/{file}" for case, (_, files) in gallery.CASES.items() for file in files}
    listed |= set(gallery.FIGURE6)
    committed = {str(p.relative_to(FIGURES)) for p in FIGURES.rglob("*.png")}
    assert committed == listed


def test_index_is_the_generated_page():
    assert (FIGURES / "README.md").read_text() == gallery.index_markdown()


@pytest.mark.parametrize("case", list(gallery.CASES))
def test_listed_figures_are_what_the_study_writes(case):
    """Each listed file name is one a plot writer of astpe_mdao writes (the generator also checks
    at run time that each case wrote exactly its list), and each case file exists."""
    command, files = gallery.CASES[case]
    assert command in ("run", "optimize")
    assert (ROOT / "cases" / f"{case}.toml").is_file()
    source = "\n".join(p.read_text() for p in (ROOT / "astpe_mdao").rglob("*.py")
                       if p.name != "gallery.py")
    for file in files:
        assert f'"{file}"' in source, f"no plot writer writes {file}"


def test_gallery_is_modest_in_size():
    size = sum(p.stat().st_size for p in FIGURES.rglob("*.png"))
    assert size < 10e6
