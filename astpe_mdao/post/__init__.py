"""Post-processing: recorder database -> tables, plots and reports (may import OpenMDAO)."""
