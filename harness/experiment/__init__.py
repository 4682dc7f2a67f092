"""Experiments: the trial loop, the sweep over the grid, the results store."""
