"""Presenting results: the one table of law names and colours, the paper's figures, the
findings and reports, per-run plots, the 3-D replay and the diagrams' SVGs."""
