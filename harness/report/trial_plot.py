"""A trial drawn over the town: every plan run's path, the locations it searched, what it found."""

from __future__ import annotations

from pathlib import Path

from clt_world import World

SEARCHED = "tab:orange"


def plot_trial(world: World, outcome, out: Path) -> None:
    """``outcome``: a :class:`harness.experiment.trial.TrialOutcome` whose runs kept their paths."""
    import matplotlib.pyplot as plt

    from harness.report.path_plot import save, town_axes

    row = outcome.row
    searched = {loc: SEARCHED for entry in row.runs for loc in entry.locations}
    fig, ax = town_axes(world, row.map, f"{row.task} / {row.construal} / {row.map} / seed {row.seed}: {row.result} "
                                        f"after {row.plan_runs} run(s)", searched)
    cmap = plt.get_cmap("viridis")
    n = max(1, len(outcome.results))
    for k, (entry, result) in enumerate(zip(row.runs, outcome.results)):
        colour = cmap(k / max(1, n - 1)) if n > 1 else "tab:red"
        if result.path:
            xs, zs = zip(*result.path)
            label = f"run {entry.index}: {entry.outcome}" + (f" ({', '.join(entry.found)})" if entry.found else "")
            ax.plot(xs, zs, "-", color=colour, lw=1.1, label=label)
            ax.plot(xs[0], zs[0], "^", color=colour, ms=7)
        ax.plot(*entry.end, "s", color=colour, ms=6)
    if searched:
        ax.plot([], [], "s", mfc="none", mec=SEARCHED, ms=8, label="location searched")
    ax.plot([], [], "^", color="black", label="a run's start")
    ax.plot([], [], "s", color="black", label="a run's end")
    save(fig, ax, out)
