# The same environment as pyproject.toml, for conda/mamba users and Binder.
#   mamba env create -f environment.yml && mamba activate ctrlmodels
# tests/test_environment.py keeps the two lists in step.
name: ctrlmodels
channels:
  - conda-forge
dependencies:
  - python>=3.11
  - control>=0.10.1,<0.11
  - sympy>=1.14,<1.15
  - numpy>=2.0,<3
  - scipy>=1.13,<2
  - matplotlib>=3.11,<3.12
  - ipywidgets>=8.1,<8.2
  - anywidget>=0.9.13,<0.12
  - jupyterlab>=4.2,<5
  - pint>=0.24,<0.27
  - schemdraw>=0.19,<0.24
  # test and development tools (the "test" extra)
  - pytest>=8,<10
  - nbval>=0.11,<0.12
  - hypothesis>=6.100,<7
  - numpydoc>=1.8,<2
  - ruff>=0.6
  - playwright>=1.50,<2
  - jupyter-book>=1.0.4,<2
  - pip
  - pip:
      - --no-deps
      # from PyPI (it has no dependencies): the self-check quizzes of ctrlmodels.exercises
      - jupyterquiz>=2.9,<3
      # from PyPI (needs only sphinx): MathJax served from the book's own files
      - sphinx-mathjax-offline>=0.0.2,<0.1
      - -e .
