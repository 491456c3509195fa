"""The report's sections, one module per study as reports/captions/ (whose captions they place): each turns the
analysis files, figures and tables of its study into an html.Section; reports.report assembles them into index.html.

validation (chapter 2's benchmarks, Sec. 2.10, the energy ledger), scaling (Sec. 2.12), mixer (chapter 3), decaying
(chapter 5), same_field (chapter 5 beyond the thesis), forced (chapter 6), kernels (chapter 7), glance (the first
section) and provenance (the last); common holds the figure / table blocks and file readers they share.
"""
