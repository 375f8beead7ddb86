# pre-commit install   (once, in a clone with the test extras: pip install -e '.[test]')
# Local hooks: they run the ruff pinned in pyproject's test extras, so a commit is checked
# by the same version as CI (.ci/run), and need no download.
repos:
  - repo: local
    hooks:
      - id: ruff-check
        name: ruff check
        entry: ruff check --force-exclude
        language: system
        types: [python]
      - id: ruff-format
        name: ruff format --check
        entry: ruff format --check --force-exclude
        language: system
        types: [python]
      - id: derive-check
        name: generated/ matches derive/ (python -m derive --check)
        entry: python -m derive --check
        language: system
        pass_filenames: false
        files: ^(derive/|generated/)
