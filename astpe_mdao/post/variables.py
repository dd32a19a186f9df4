"""The table of promoted variables in ``docs/variables.md``, generated from the study models
(each registered study's ``example_case``).

``python -m astpe_mdao.post.variables`` prints it; a test keeps the document in step.
"""

from pathlib import Path


def variables_markdown(root=None):
    """Markdown table of every promoted output of each study model: name, units, size, meaning."""
    from astpe_mdao.case import load_case
    from astpe_mdao.problem import build_problem
    from astpe_mdao.studies import all_studies

    root = Path(root) if root else Path(__file__).resolve().parents[2]
    parts = []
    for s in all_studies():
        study, fname = s.name, s.example_case
        prob = build_problem(load_case(root / "cases" / fname), name=f"variables_{study}")
        prob.final_setup()
        rows, seen = [], set()
        outputs = prob.model.list_outputs(
            prom_name=True, units=True, desc=True, shape=True, out_stream=None
        )
        for abs_name, m in outputs:
            if m["prom_name"] in seen:
                continue
            seen.add(m["prom_name"])
            comp = abs_name.rsplit(".", 1)[0]
            size = m["shape"][0] if len(m["shape"]) == 1 else m["shape"]
            rows.append(f"| `{m['prom_name']}` | {m['units']} | {size} | `{comp}` | {m['desc']} |")
        parts.append(
            f"## Study `{study}` (from `cases/{fname}`)\n\n"
            "| name | units | size | component | meaning |\n|---|---|---|---|---|\n"
            + "\n".join(rows)
        )
    return "\n\n".join(parts) + "\n"


if __name__ == "__main__":
    print(variables_markdown(), end="")
