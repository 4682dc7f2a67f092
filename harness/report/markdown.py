"""Markdown text for the report: pipe tables of already formatted cells."""

from __future__ import annotations

import pandas as pd


def escape(text: object) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def markdown_table(cells: pd.DataFrame, index_title: str) -> str:
    """A GitHub pipe table: the index as the first column, then ``cells``' columns."""
    header = [index_title, *map(str, cells.columns)]
    lines = ["| " + " | ".join(escape(h) for h in header) + " |",
             "|" + "|".join([":---"] + ["---:"] * len(cells.columns)) + "|"]
    for label, row in cells.iterrows():
        lines.append("| " + " | ".join(escape(v) for v in [label, *row.tolist()]) + " |")
    return "\n".join(lines)
