"""Which trials form one condition, and the column label each condition gets in the report.

A condition is one resolved config (``config_hash``) in one results directory: two stores of the
same config are kept apart (they may differ in backend or code version), and a directory may hold
several configs. The label is the config's ``name``, made unique with the hash's first 8 digits
and then the directory when needed.
"""

from __future__ import annotations

from dataclasses import dataclass

import pandas as pd


@dataclass(frozen=True)
class Condition:
    label: str
    name: str
    config_hash: str
    source: str
    trials: int
    backends: tuple[str, ...]
    vector_sources: tuple[str, ...]
    code_versions: tuple[str, ...]


def label_conditions(rows: pd.DataFrame, reserved: tuple[str, ...] = ()) -> tuple[pd.DataFrame, list[Condition]]:
    """``rows`` with a ``label`` column, and the conditions in order of first appearance; a
    name in ``reserved`` (a label the report uses for something else) gets the hash too."""
    groups = rows[["source", "config_hash", "condition"]].drop_duplicates()
    name_counts = groups["condition"].value_counts()
    name_hash_counts = groups.groupby(["condition", "config_hash"]).size()
    labels: dict[tuple[str, str], str] = {}
    for source, config_hash, name in groups.itertuples(index=False):
        label = name
        if name_counts[name] > 1 or name in reserved:
            label += f" {config_hash[:8]}"
        if name_hash_counts[(name, config_hash)] > 1:
            label += f" ({source})"
        labels[(source, config_hash)] = label
    labelled = rows.assign(label=[labels[(s, h)] for s, h in zip(rows["source"], rows["config_hash"])])
    conditions = []
    for (source, config_hash), label in labels.items():
        part = labelled[labelled["label"] == label]
        conditions.append(Condition(
            label=label, name=str(part["condition"].iloc[0]), config_hash=config_hash, source=source,
            trials=len(part), backends=distinct(part["backend"]), vector_sources=distinct(part["vector_source"]),
            code_versions=distinct(part["code_version"])))
    return labelled, conditions


def distinct(values: pd.Series) -> tuple[str, ...]:
    return tuple(sorted(set(values)))
