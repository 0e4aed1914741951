"""Test configuration: headless plotting, quiet progress bars."""

import os

os.environ.setdefault("MPLBACKEND", "Agg")
os.environ.setdefault("FEBEAM_PROGRESS", "0")
