"""quadsearch's analysis commands: tables and figures from what qs-eval and the trainers write
(docs/evaluation.md, docs/training.md). Standard library only; gnuplot draws the figures.
deploy/analysis/qs-analysis is the entry point; cli.py lists the commands."""
