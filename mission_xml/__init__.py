"""Malmo 0.37 mission XML for the town map (issue [B])."""
