"""``make mutate``: mutation testing (mutmut) of the pure and decisive modules, group by group.

Each group of ``groups.toml`` runs in its own directory ``.mutation/<group>/``, which holds links
to the checkout and a ``pyproject.toml`` naming the group's modules and test files for mutmut
(mutmut copies the code to ``mutants/`` there and never touches the checkout). Afterwards:

- ``.mutation/scores.md``: killed / mutants per module, the mutation score;
- ``.mutation/survivors.txt``: every mutant no test killed, with its diff (what ``mutmut show``
  prints), for a test to be written or an entry in ``tests/MUTANTS.md``.

``python tests/mutation/run.py [GROUP ...]`` runs the named groups only; ``--jobs N`` sets mutmut's
parallel children. A second run of a group reuses what mutmut kept and checks what changed.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
import tomllib
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
WORK = ROOT / ".mutation"
GROUPS = Path(__file__).with_name("groups.toml")
LINKED = ("harness", "clt_world", "mission_xml", "mock_minecraft", "tests", "configs")
KILLED = {"killed", "timeout", "caught by type check", "segfault"}


def group_config(group: dict) -> str:
    """The ``[tool.mutmut]`` table of one group."""
    return "\n".join([
        "[tool.mutmut]",
        'source_paths = ["harness"]',
        f"only_mutate = {json.dumps(group['mutate'])}",
        f"pytest_add_cli_args_test_selection = {json.dumps(group['tests'])}",
        'pytest_add_cli_args = ["-p", "no:cacheprovider", "-q"]',
        'also_copy = ["configs", "clt_world", "mission_xml", "mock_minecraft"]',
        "use_git_change_detection = false",
        ""])


def prepare(name: str, group: dict) -> Path:
    where = WORK / name
    where.mkdir(parents=True, exist_ok=True)
    for entry in LINKED:
        link = where / entry
        if not link.is_symlink():
            link.symlink_to(ROOT / entry)
    config = where / "pyproject.toml"
    text = group_config(group)
    if not config.is_file() or config.read_text(encoding="utf-8") != text:
        config.write_text(text, encoding="utf-8")
    return where


def mutmut(where: Path, *args: str, **kw) -> subprocess.CompletedProcess:
    exe = Path(sys.executable).with_name("mutmut")
    return subprocess.run([str(exe), *args], cwd=where, text=True, **kw)


def module_of(mutant: str) -> str:
    """``harness.planning.plans.x_f__mutmut_3`` -> ``harness/planning/plans.py``."""
    parts = mutant.split(".")
    while parts and not (parts[-1].startswith("x_") or parts[-1].startswith("xǁ")):
        parts.pop()
    module = "/".join(parts[:-1])
    return f"{module}/__init__.py" if (ROOT / module).is_dir() else f"{module}.py"


#: Run inside a group's directory: every mutant's status, and the diff of each one not killed, as JSON
#: (one process per group: ``mutmut show`` per mutant would start mutmut hundreds of times).
_RESULTS = """
import json, sys
from mutmut.__main__ import SourceFileMutationData, status_by_exit_code, walk_mutatable_files
from mutmut.mutation.diff_apply import get_diff_for_mutant
killed = set(json.loads(sys.argv[1]))
out = {}
for path in walk_mutatable_files():
    data = SourceFileMutationData(path=path)
    data.load()
    for name, code in data.exit_code_by_key.items():
        status = status_by_exit_code[code]
        out[name] = (status, "" if status in killed else get_diff_for_mutant(name, path=path))
print(json.dumps(out))
"""


def results(where: Path) -> dict[str, tuple[str, str]]:
    """mutant -> (status, diff; empty for a killed one)."""
    run = subprocess.run([sys.executable, "-c", _RESULTS, json.dumps(sorted(KILLED))], cwd=where, text=True,
                         capture_output=True, check=True)
    return {name: (status, diff) for name, (status, diff) in json.loads(run.stdout).items()}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("groups", nargs="*", help="groups of groups.toml (default: all)")
    parser.add_argument("--jobs", type=int, default=int(os.environ.get("MUTATE_JOBS", "2")))
    args = parser.parse_args(argv)
    groups = tomllib.loads(GROUPS.read_text(encoding="utf-8"))
    unknown = [g for g in args.groups if g not in groups]
    if unknown:
        parser.error(f"unknown group(s) {', '.join(unknown)}; groups.toml has {', '.join(groups)}")
    chosen = args.groups or list(groups)
    for name in chosen:
        t0 = time.monotonic()
        where = prepare(name, groups[name])
        print(f"== {name}: mutating {', '.join(groups[name]['mutate'])}", flush=True)
        run = mutmut(where, "run", "--max-children", str(args.jobs), capture_output=True)
        (where / "run.log").write_text(run.stdout + run.stderr, encoding="utf-8")
        if run.returncode != 0:
            print(f"mutmut failed in {where} (see {where / 'run.log'})", file=sys.stderr)
            return run.returncode
        print(f"   {time.monotonic() - t0:.0f} s", flush=True)
    report()
    return 0


def report() -> None:
    """scores.md and survivors.txt over every group that has results."""
    groups = tomllib.loads(GROUPS.read_text(encoding="utf-8"))
    rows, survivors = [], []
    for name in groups:
        where = WORK / name
        if not (where / "mutants").is_dir():
            continue
        per_module: dict[str, Counter] = {}
        for mutant, (status, diff) in results(where).items():
            per_module.setdefault(module_of(mutant), Counter())[status] += 1
            if status not in KILLED:
                survivors.append(f"# [{name}] {mutant}: {status}\n{diff.rstrip()}\n")
        for module, counts in sorted(per_module.items()):
            total = sum(counts.values())
            killed = sum(n for s, n in counts.items() if s in KILLED)
            rows.append(f"| {name} | `{module}` | {killed} / {total} | {100 * killed / total:.1f}% |")
    table = ["| group | module | killed / mutants | score |", "| --- | --- | --- | --- |", *rows]
    (WORK / "scores.md").write_text("\n".join(table) + "\n", encoding="utf-8")
    (WORK / "survivors.txt").write_text("\n".join(survivors), encoding="utf-8")
    print("\n".join(table))
    print(f"{len(survivors)} mutant(s) survived: {WORK / 'survivors.txt'}")


if __name__ == "__main__":
    sys.exit(main())
