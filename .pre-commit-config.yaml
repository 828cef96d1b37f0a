# `pre-commit install` once; then each commit runs what `make lint` runs, with the clone's
# own tools (no hook repositories to fetch).
repos:
  - repo: local
    hooks:
      - id: ruff-check
        name: ruff check
        entry: .venv/bin/ruff check --force-exclude
        language: system
        types: [python]
      - id: ruff-format
        name: ruff format
        entry: .venv/bin/ruff format --check --force-exclude
        language: system
        types: [python]
      - id: code-shape
        name: layers and function sizes (tests/core/test_code_shape.py, test_layering.py)
        entry: .venv/bin/python -m pytest -q tests/core/test_code_shape.py tests/core/test_layering.py
        language: system
        pass_filenames: false
        types: [python]
