"""The run report of tools/report.py: run.py (a run directory as the report sees it),
figures.py (the generic figures and the drawing API of the chapters' plugins),
tables.py (report.md, report.html)."""
