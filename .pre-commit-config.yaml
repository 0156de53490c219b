# Contributors: `pip install pre-commit && pre-commit install` runs these on every commit.
# CI runs the same two checks (`ruff check .` and `ruff format --check .`, in .ci/run).
repos:
  - repo: https://github.com/astral-sh/ruff-pre-commit
    rev: v0.17.8
    hooks:
      - id: ruff
      - id: ruff-format
