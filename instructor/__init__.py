"""Instructor tools for ctrlmodels assignments: ``assign.py`` and ``grade.py`` (not installed).

Students never need these; their self-checks come from ``ctrlmodels.exercises``.
"""
