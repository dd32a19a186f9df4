"""Repository hygiene: tracked files cite references relative to the repository root
(``../shared/reference/<file>``) or by publication, never by one machine's absolute folders."""

import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

#: Absolute folders that exist only on a developer machine or a CI runner. Built by
#: concatenation so that this file does not contain the patterns it looks for.
MACHINE_PATHS = tuple("/" + name + "/" for name in ("work", "tmp", "home", "root", "farm"))
BINARY = (".png", ".sql", ".npz", ".pdf")


def test_no_machine_paths():
    if shutil.which("git") is None:
        pytest.skip("git is not available")
    r = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=False)
    if r.returncode != 0:
        pytest.skip("not a git checkout")
    found = []
    for name in r.stdout.decode().split("\0"):
        path = ROOT / name
        if not name or name.endswith(BINARY) or not path.is_file():
            continue
        text = path.read_text(errors="ignore")
        for n, line in enumerate(text.splitlines(), 1):
            if any(p in line for p in MACHINE_PATHS):
                found.append(f"{name}:{n}: {line.strip()}")
    assert not found, "absolute machine paths in tracked files:\n" + "\n".join(found)
