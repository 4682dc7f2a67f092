"""A trial drawn over the town: every plan run's path, the locations it searched, what it found."""

from __future__ import annotations

from pathlib import Path

from harness.world import World


def plot_trial(world: World, outcome, out: Path) -> None:
    """``outcome``: a :class:`harness.experiment.trial.TrialOutcome` whose runs kept their paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle

    row = outcome.row
    e = world.town.extent
    fig, ax = plt.subplots(figsize=(10, 8.5))
    ax.imshow(world.maze.blocked, cmap="Greys", extent=(e.xmin, e.xmax, e.zmax, e.zmin), alpha=0.5)
    searched = {loc for entry in row.runs for loc in entry.locations}
    for loc in world.town.locations(row.map):
        r = loc.rect
        colour = "tab:orange" if loc.name in searched else "tab:blue"
        ax.add_patch(Rectangle((r.xmin, r.zmin), r.xmax - r.xmin, r.zmax - r.zmin, fill=False, color=colour,
                               lw=1.5 if loc.name in searched else 0.8))
        ax.text(r.xmin, r.zmin - 1, loc.name, fontsize=7, color=colour)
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
    ax.set_xlabel("x (east)")
    ax.set_ylabel("z (south)")
    ax.set_title(f"{row.task} / {row.construal} / {row.map} / seed {row.seed}: {row.result} "
                 f"after {row.plan_runs} run(s)")
    if row.runs:
        ax.legend(loc="lower right", fontsize=6)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110, bbox_inches="tight")
    plt.close(fig)
