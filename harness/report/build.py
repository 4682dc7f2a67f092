"""The report of one or more results directories: Markdown, one CSV per table, Figure 5 and the
trial rows as the authors' ``.xlsx``, all in one output directory.

Numbers come from :mod:`harness.report.tables` and :mod:`harness.report.ttests` per condition;
this module only lays them out (side by side, and next to the paper's with ``compare_paper``)
and writes the files.
"""

from __future__ import annotations

import dataclasses
import logging
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from harness.registry import PluginError, load_plugins
from harness.report import tables
from harness.report.authors_xlsx import write_authors_xlsx
from harness.report.conditions import Condition, label_conditions
from harness.report.figure5 import plot_figure5
from harness.report.layout import PAPER, Measure, cell, delta_cell, side_by_side
from harness.report.markdown import markdown_table
from harness.report.axes import baseline, construals, maps
from harness.report.axes import label as method_label
from harness.report.paper import PaperResults, paper_results
from harness.report.results import Source, read_results
from harness.report.ttests import paper_style, welch_success_tests

log = logging.getLogger(__name__)

DISTANCE = Measure("Distance* (10^5)", "distance_mean", "distance_sd", 1)
SUCCESS = Measure("Success Rate (%)", "success_pct", decimals=2, interval=("success_lo", "success_hi"))
TRIALS = Measure("Trials", "trials", decimals=0, compare=False)
PLAN_TIME = Measure("Plan Time* (s)", "plan_time_s_mean", "plan_time_s_sd", 3)
TABLE2 = (DISTANCE, Measure("Survey Agreement (%)", "survey_agreement", compare=False, shared=True), SUCCESS, TRIALS)
TABLE3 = (DISTANCE, SUCCESS, TRIALS)
TABLE4 = (PLAN_TIME, DISTANCE, SUCCESS, TRIALS)


def figure5_measures(map_names: Sequence[str]) -> tuple[Measure, ...]:
    """Figure 5's columns: each map's success rate, then the drop from the first map to the last."""
    return (*(Measure(m.title(), m, decimals=1, interval=(f"{m}_lo", f"{m}_hi")) for m in map_names),
            Measure(f"{map_names[0].title()} → {map_names[-1].title()}", "drop", decimals=1))

#: What every table's success rates carry, said once under each.
INTERVAL_NOTE = ("Success rates carry their 95 % Wilson score interval, [low, high]: the rates these trials are "
                 "consistent with; where two intervals overlap much, these trials do not tell the two apart (the "
                 "t-tests say how sure a difference is).")
PAPER_PANEL = "the paper (published)"
TTEST_NUMBERS = ("n_a", "n_b", "success_a", "success_b", "t", "df", "p")
#: The terminal's width: the headline printed by ``clt report`` fits it (the files hold the wide tables).
TERMINAL_COLUMNS = 100

FILES = {
    "report": "report.md", "table2": "table2_by_task.csv", "table3": "table3_by_map.csv",
    "table4": "table4_by_construal.csv", "ttests": "ttests_success.csv",
    "figure5_csv": "figure5_success_by_map.csv", "figure5": "figure5.png", "xlsx": "trials.xlsx",
    "census": "census_by_task.csv", "census_totals": "census_totals_by_map.csv",
}


@dataclass(frozen=True)
class Report:
    out: Path
    headline: str                 # Table 4 as Markdown
    conditions: list[Condition]
    sources: list[Source]

    def path(self, key: str) -> Path:
        return self.out / FILES[key]


@dataclass(frozen=True)
class Section:
    """One table of the report: its title, note, numbers (CSV) and cells (Markdown)."""
    key: str
    title: str
    note: str
    index_title: str
    numeric: pd.DataFrame
    cells: pd.DataFrame

    def markdown(self) -> str:
        return f"## {self.title}\n\n{self.note}\n\n{markdown_table(self.cells, self.index_title)}\n"


def build_report(directories: Sequence[Path], out: Path, *, compare_paper: bool = False,
                 census: bool = False) -> Report:
    """Read the stores, compute every table per condition and write the report into ``out``;
    ``census``: with the census of every trial world (:mod:`harness.report.visibility`)."""
    rows, sources = read_results(list(directories))
    import_recorded_plugins(sources)
    rows, conditions = label_conditions(rows, reserved=(PAPER,))
    methods, map_names = construals(rows["construal"]), maps(rows["map"])
    paper = paper_results()
    paper = dataclasses.replace(paper, construal_names={m: method_label(m, paper.construal_names) for m in
                                                        (*paper.construal_names, *methods)})
    per_condition = {c.label: rows[rows["label"] == c.label] for c in conditions}
    compared = paper if compare_paper else None

    def each(table):
        return {label: table(r) for label, r in per_condition.items()}

    by_construal, by_map_and_construal = each(tables.by_construal), each(tables.success_by_map_and_construal)
    tests = each(welch_success_tests)
    sections = [
        table_section("table2", "Table 2: by task item", "Distance* and its standard deviation over successful "
                      "trials only, in the paper's unit (mean distance_cm / 1e4). Survey agreement is the paper's "
                      f"(clt_world/data/paper_results.yaml). {INTERVAL_NOTE}", "Task Item",
                      each(lambda r: tables.by_task(r, paper.task_order, paper.survey_agreement)), TABLE2,
                      compared.tasks if compared else None, paper.task_order, task_display(paper)),
        table_section("table3", "Table 3: by map complexity", f"Distance* over successful trials only. {INTERVAL_NOTE}",
                      "Map Complexity", each(tables.by_map), TABLE3, compared.maps if compared else None, map_names),
        table_section("table4", "Table 4: by construal method", "Plan time* (seconds: the paper printed minutes, "
                      "shown here in seconds) and distance* over successful trials only. " + INTERVAL_NOTE,
                      "Construal Method", by_construal, TABLE4,
                      compared.construals if compared else None, methods, paper.construal_names),
        *(census_sections(rows, sources, paper) if census else ()),
        ttest_section(tests, compared, paper),
        table_section("figure5_csv", "Figure 5: success rate (%) by map complexity",
                      "Per construal method and map; the last column is the change from the low to the high map "
                      f"in percentage points. {INTERVAL_NOTE}", "Construal Method", by_map_and_construal,
                      figure5_measures(map_names), compared.figure5 if compared else None, methods, paper.construal_names),
    ]
    out.mkdir(parents=True, exist_ok=True)
    for s in sections:
        s.numeric.to_csv(out / FILES[s.key], index_label=s.numeric.index.names if s.key == "ttests" else s.index_title)
    write_figure5(by_map_and_construal, by_construal, compared, paper.construal_names, out / FILES["figure5"])
    write_authors_xlsx(per_condition, conditions, paper.task_order, out / FILES["xlsx"])
    failed = failed_trial_pictures(rows, out)
    text = report_markdown(sections, conditions, sources, compare_paper) + failed_section(failed)
    (out / FILES["report"]).write_text(text, encoding="utf-8")
    log.info("report of %d trials in %d condition(s) written to %s", len(rows), len(conditions), out)
    return Report(out=out, headline=headline(by_construal, tests, paper, compared), conditions=conditions,
                  sources=sources)


def headline(by_construal: Mapping[str, pd.DataFrame], tests: Mapping[str, pd.DataFrame], names: PaperResults,
             paper: PaperResults | None, width: int = TERMINAL_COLUMNS) -> str:
    """Table 4 for the terminal, one row per condition and method so that it fits ``width``
    columns however many conditions there are (the wide side-by-side tables are in the files),
    then each method's t-test against none with the trials on each side."""
    several = len(by_construal) > 1
    records = []
    for label, table in by_construal.items():
        for construal, r in table.iterrows():
            record = {"Condition": label} if several else {}
            record["Method"] = names.construal_names.get(construal, construal)
            record["Success (%) [95 % CI]"] = cell(r["success_pct"], None, 1, (r["success_lo"], r["success_hi"]))
            if paper is not None:
                record["Paper (%)"] = cell(paper.construals["success_pct"].get(construal, np.nan), None, 2)
            record["Trials"] = f"{r['trials']:.0f}"
            record[PLAN_TIME.title] = cell(r["plan_time_s_mean"], r["plan_time_s_sd"], PLAN_TIME.decimals)
            record[DISTANCE.title] = cell(r["distance_mean"], r["distance_sd"], DISTANCE.decimals)
            records.append(record)
    frame = pd.DataFrame(records)
    text = markdown_table(frame.set_index(frame.columns[0]), frame.columns[0])
    for dropped in (DISTANCE.title, PLAN_TIME.title):    # the least needed first, while it is too wide
        if max(map(len, text.splitlines())) <= width or dropped not in frame:
            break
        frame = frame.drop(columns=dropped)
        text = markdown_table(frame.set_index(frame.columns[0]), frame.columns[0])
    base = baseline()
    lines = [text, "", f"Welch t-tests of success against {base} (n: trials on each side; all pairs in report.md):"]
    for label, t in tests.items():
        for (a, b), r in t.iterrows():
            if a != base:
                continue
            lines.append(f"  {label + ': ' if several else ''}{names.construal_names.get(b, b)}: "
                         f"{r['success_b']:.1f} % vs {base} {r['success_a']:.1f} % (n {r['n_b']:.0f} / {r['n_a']:.0f}), "
                         f"{paper_style(r['t'], r['df'], r['p'])}")
    return "\n".join(lines)


#: At most this many failed trials are drawn (each from its record); the rest are listed.
MAX_FAILED_PICTURES = 200


def failed_trial_pictures(rows: pd.DataFrame, out: Path) -> list[tuple[str, str | None]]:
    """Each failed trial that has a record: (what it was, its picture relative to ``out``, drawn from
    the record alone by :mod:`harness.report.record_view`), at most :data:`MAX_FAILED_PICTURES` drawn."""
    from clt_world import load_world
    from harness.config import Config
    from harness.malmo.record import RecordError, read_record
    from harness.report.record_view import plot_record

    failed = rows[(rows["result"] == "failure") & rows["record"].notna()]
    found: list[tuple[str, str | None]] = []
    world = None
    for n, row in enumerate(failed.itertuples(index=False)):
        record = Path(row.source) / row.record
        what = f"{row.condition}: {row.task} / {row.construal} / {row.map} / seed {row.seed}"
        if not record.is_file() or n >= MAX_FAILED_PICTURES:
            found.append((what, None))
            continue
        slug = re.sub(r"[^A-Za-z0-9.-]+", "_", f"{row.task}_{row.construal}_{row.map}_{row.seed}")
        picture = Path("failed") / f"{slug}_{row.config_hash[:8]}.png"
        try:
            if world is None:      # the town's data, as the harness finds it (CLT_DATA or ../shared)
                world = load_world(Config().clt_dir)
            (out / picture).parent.mkdir(parents=True, exist_ok=True)
            plot_record(world, read_record(record, partial=True), out / picture)
        except RecordError as exc:
            log.warning("failed trial %s: its record cannot be drawn: %s", what, exc)
            found.append((what, None))
            continue
        found.append((what, picture.as_posix()))
    return found


def failed_section(failed: list[tuple[str, str | None]]) -> str:
    if not failed:
        return ""
    lines = ["## Failed trials", "", "Each drawn from its record (`clt show RECORD` for the timeline).", ""]
    lines += [f"- [{what}]({picture})" if picture else f"- {what} (no picture: record missing or not drawn)"
              for what, picture in failed]
    return "\n".join(lines) + "\n"


def write_figure5(rates: Mapping[str, pd.DataFrame], by_construal: Mapping[str, pd.DataFrame],
                  paper: PaperResults | None, names: Mapping[str, str], out: Path) -> Path:
    """Figure 5 per condition; with ``paper``, its published panel beside ours and ours minus it below."""
    panels = dict(rates)
    overall = {label: t["success_pct"].to_dict() for label, t in by_construal.items()}
    differences = {}
    if paper is not None:
        columns = [m for m in maps() if m in paper.figure5.columns]
        differences = {label: r[columns] - paper.figure5.reindex(r.index)[columns] for label, r in rates.items()}
        panels[PAPER_PANEL] = paper.figure5
        overall[PAPER_PANEL] = paper.construals["success_pct"].to_dict()
    return plot_figure5(panels, overall, names, out, differences)


def import_recorded_plugins(sources: Sequence[Source]) -> None:
    """The plugin modules the stores' conditions were run with, imported where they can be (so
    that their methods are labelled and coloured as registered); one that cannot is named, and
    its methods are shown under their own names."""
    for source in sources:
        for settings in source.settings.values():
            try:
                load_plugins(tuple(settings.get("plugins") or ()))
            except PluginError as exc:
                log.warning("%s: %s", source.store, exc)


def task_display(paper: PaperResults) -> dict[str, str]:
    """The paper's name of each task, with the truth.xlsx name when it differs."""
    return {t: p if p == t else f"{p} ({t})" for t, p in paper.task_names.items()}


def renamed(frame: pd.DataFrame, names: Mapping[str, str] | None) -> pd.DataFrame:
    return frame.rename(index=lambda i: names.get(i, i)) if names else frame


def table_section(key: str, title: str, note: str, index_title: str, per_condition: Mapping[str, pd.DataFrame],
                  measures: Sequence[Measure], paper: pd.DataFrame | None, order: Sequence[str],
                  names: Mapping[str, str] | None = None) -> Section:
    numeric, cells = side_by_side(per_condition, measures, paper, order)
    return Section(key, title, note + (" Δ: ours minus the paper's." if paper is not None else ""), index_title,
                   numeric, renamed(cells, names))


def census_sections(rows: pd.DataFrame, sources: Sequence[Source], paper: PaperResults) -> list[Section]:
    """Per task and map, the share of seeds in which the task can be seen or made from what is
    seen, beside its success rate; and per map the census totals."""
    from clt_world import load_world
    from harness.config import Config
    from harness.report.visibility import census_totals, condition_censuses, task_visibility

    world = load_world(Config().clt_dir)
    censuses = condition_censuses(rows, sources, world)
    if not censuses:
        return []
    several = len(censuses) > 1
    by_task, totals = [], []
    for label, worlds in censuses.items():
        tag = f" [{label}]" if several else ""
        table = task_visibility(rows[rows["label"] == label], worlds, world, paper.task_order)
        by_task.append(table.add_suffix(tag))
        totals.append(census_totals(worlds).add_suffix(tag))
    numeric = pd.concat(by_task, axis=1)
    cells = numeric.map(lambda v: "" if pd.isna(v) else f"{v:.0f}")
    counts = pd.concat(totals, axis=1)
    return [
        Section("census", "Table 2, census: can the task be seen?",
                "Per task and map, the share (%) of seeds whose world, as Malmo draws it and vanilla settles it "
                "(the world census, `clt mission --census`), shows the task item to an agent on the ground "
                "(seen: an item or block of its Malmo type in some location), or lets it be made from what is "
                "seen (makeable: the item, or every item of one of its recipe expansion depths), and the success "
                "rate (%) of the same trials.", "Task Item", numeric, renamed(cells, task_display(paper))),
        Section("census_totals", "Census totals by map", "DrawItems summed over the seeds: drawn, seen on the "
                "ground in their column, moved (pushed out of a block and off it, still on the ground), hidden "
                "(on a block: out of item_obs from the ground), removed (by a later cuboid, line or sphere); "
                "DrawBlocks and floating blocks (at head height over a free column).", "Map",
                counts, counts.astype("Int64").astype(str)),
    ]


def ttest_section(per_condition: Mapping[str, pd.DataFrame], paper: PaperResults | None,
                  names: PaperResults) -> Section:
    """Welch's t-tests, written as the paper writes them, per condition (and the paper's; Δ |t|)."""
    index = list(dict.fromkeys(i for t in per_condition.values() for i in t.index))
    if paper is not None:
        index += [i for i in paper.ttests.index if i not in index]
    sources = {**per_condition, **({PAPER: paper.ttests} if paper is not None else {})}
    several = len(sources) > 1
    numeric, cells = pd.DataFrame(index=pd.MultiIndex.from_tuples(index, names=["a", "b"])), pd.DataFrame(index=index)
    for label, tests in sources.items():
        t = tests.reindex(index)
        tag = f" [{label}]" if several else ""
        for col in TTEST_NUMBERS:
            if col in t:
                numeric[col + tag] = t[col].to_numpy()
        if label != PAPER:
            cells["Success (%) a / b" + tag] = [f"{sa:.2f} / {sb:.2f}" if np.isfinite(sa) and np.isfinite(sb)
                                                else "n/a" for sa, sb in zip(t["success_a"], t["success_b"])]
            cells["n a / b" + tag] = [f"{na:.0f} / {nb:.0f}" if np.isfinite(na) and np.isfinite(nb) else "n/a"
                                      for na, nb in zip(t["n_a"], t["n_b"])]
        cells["t-test" + tag] = [paper_style(*v) for v in zip(t["t"], t["df"], t["p"])]
    if paper is not None:
        printed = paper.ttests.reindex(index)["t"].to_numpy()
        for label, tests in per_condition.items():
            diff = np.abs(tests.reindex(index)["t"].to_numpy()) - printed
            numeric[f"delta_abs_t [{label}]"] = diff
            cells[f"Δ |t| [{label}]"] = [delta_cell(d, 4) for d in diff]
    construal = names.construal_names
    cells.index = [f"{construal.get(a, a)} vs {construal.get(b, b)}" for a, b in index]
    note = ("Welch's two-sample t-tests of trial success (1 success, 0 failure per trial); t = (mean of b - "
            "mean of a) / its standard error, df the Welch-Satterthwaite degrees of freedom (rounded, as the "
            "paper prints them), p two-sided; n the trials on each side (the paper's grid has 300 a method). "
            "A large p says these trials do not tell the two methods apart, not that they are alike.")
    if paper is not None:
        note += (" The paper prints |t|, so Δ compares |t|. Its df are not Welch's: all six equal n_a + n_b - 2 "
                 "for one set of group sizes (clt_world/data/paper_results.yaml).")
    return Section("ttests", "Welch t-tests of success between construal methods", note, "a vs b", numeric, cells)


def report_markdown(sections: Sequence[Section], conditions: Sequence[Condition], sources: Sequence[Source],
                    compare_paper: bool) -> str:
    lines = ["# Construal Level Theory planning: results", ""]
    lines.append("Tables and figure as in the paper's section 5"
                 + (", each next to the paper's published numbers" if compare_paper else "") + ".")
    lines += ["", "## Results read", "", "| store | finished trials | stored with an error |", "|:---|---:|---:|"]
    lines += [f"| {s.store} | {s.done} | {s.errors} |" for s in sources]
    lines += ["", "| condition | config | config_hash | results | trials | backend | vectors | code |",
              "|:---|:---|:---|:---|---:|:---|:---|:---|"]
    lines += [f"| {c.label} | {c.name} | {c.config_hash[:12]} | {c.source} | {c.trials} | {', '.join(c.backends)} "
              f"| {', '.join(c.vector_sources)} | {', '.join(c.code_versions)} |" for c in conditions]
    lines.append("")
    for s in sections:
        lines.append(s.markdown())
        if s.key == "figure5_csv":
            lines += [f"![Figure 5: success rate by map complexity and construal]({FILES['figure5']})", ""]
    written = {FILES[s.key] for s in sections} | {FILES["figure5"], FILES["xlsx"]}
    files = ", ".join(f"`{name}`" for name in FILES.values() if name in written)
    lines += ["## Files", "", f"Next to this report: {files}. `trials.xlsx` holds the trial rows under the "
              "authors' results columns, one sheet per condition.", ""]
    return "\n".join(lines)
