"""Construals: none / direct / similarity / clustering; beliefs and facts -> predicted item locations. Pure: no I/O (issue [E])."""
