"""The study registry: every study is complete and consistent, and nothing outside
``astpe_mdao/studies/`` dispatches on a study name."""

import ast
from pathlib import Path

import pytest

from astpe_mdao.case import SCHEMA, STUDIES, load_case
from astpe_mdao.problem import build_problem
from astpe_mdao.studies import Study, all_studies, get

ROOT = Path(__file__).resolve().parents[2]
PKG = ROOT / "astpe_mdao"
NAMES = [s.name for s in all_studies()]


def test_registry_lists_every_study_module_once():
    modules = sorted(p.stem for p in (PKG / "studies").glob("*.py")
                     if p.stem not in ("__init__", "base"))
    assert sorted(type(s).__module__.rsplit(".", 1)[1] for s in all_studies()) == modules
    assert list(STUDIES) == NAMES and len(set(NAMES)) == len(NAMES)
    assert all(isinstance(get(n), Study) for n in NAMES)


@pytest.mark.parametrize("name", NAMES)
def test_study_inputs_are_schema_keys(name):
    """Every study input names a key of the schema, with the schema's own Field."""
    s = get(name)
    for inp, (key, fld) in s.inputs.items():
        node = SCHEMA
        for part in key.split("."):
            assert part in node, (inp, key)
            node = node[part]
        assert node is fld, (inp, key)
        top = key.split(".")[0]
        assert top in ("flight", "vehicle") or top in s.sections, (inp, key)
        if top == "vehicle":
            assert key.split(".")[1] in s.vehicle_sections, (inp, key)


def test_shipped_cases_each_belong_to_a_registered_study():
    for path in sorted((ROOT / "cases").glob("*.toml")):
        assert load_case(path).study in NAMES, path.name


@pytest.mark.parametrize("name", NAMES)
def test_example_case_builds_a_model_with_every_declared_output(name):
    """The study's example case loads as that study, and its model has every output the study
    offers as objective or constraint (so the case loader never accepts a name the model lacks)."""
    s = get(name)
    case = load_case(ROOT / "cases" / s.example_case)
    assert case.study == name and case.definition is s
    prob = build_problem(case, name=f"registry_{name}")
    prob.final_setup()
    promoted = {m["prom_name"] for _, m in prob.model.list_outputs(prom_name=True,
                                                                     out_stream=None)}
    assert set(s.outputs) <= promoted, set(s.outputs) - promoted
    assert set(s.inputs) - set(s.unavailable_inputs(case.data)) <= promoted


def _string_constants(path):
    tree = ast.parse(path.read_text(), str(path))
    docs = set()
    for node in ast.walk(tree):  # docstrings are prose, not dispatch
        body = getattr(node, "body", None)
        if isinstance(body, list) and body and isinstance(body[0], ast.Expr) and isinstance(
                body[0].value, ast.Constant):
            docs.add(id(body[0].value))
    return [(n.lineno, n.value) for n in ast.walk(tree)
            if isinstance(n, ast.Constant) and isinstance(n.value, str) and id(n) not in docs]


def test_no_study_name_literal_outside_studies():
    """cli, problem, case, schema and post dispatch through the registry: no study name appears
    there as a string literal."""
    files = [PKG / "cli.py", PKG / "problem.py", PKG / "case.py", PKG / "schema.py",
             *sorted((PKG / "post").glob("*.py"))]
    found = [f"{f.relative_to(ROOT)}:{line}: {v!r}" for f in files
             for line, v in _string_constants(f) if v in NAMES]
    assert not found, found


PHYSICS = ("gasdynamics", "atmosphere", "chemistry", "propulsion", "vehicle", "thermal",
           "structure", "numerics")
FRAMEWORK = ("case", "schema", "studies", "components", "problem", "cli", "model", "post",
             "optimize")


def test_physics_packages_import_no_framework_layer():
    bad = []
    for pkg in PHYSICS:
        for f in sorted((PKG / pkg).rglob("*.py")) if (PKG / pkg).is_dir() else []:
            for node in ast.walk(ast.parse(f.read_text(), str(f))):
                names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                         else [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
                for n in names:
                    parts = n.split(".")
                    if parts[0] == "astpe_mdao" and len(parts) > 1 and parts[1] in FRAMEWORK:
                        bad.append(f"{f.relative_to(ROOT)}:{node.lineno}: {n}")
    assert not bad, bad
