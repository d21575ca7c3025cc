# Jupyter Book 1.x configuration (Sphinx-based).
title: Walking on Uneven Terrain
author: The Walking on Uneven Terrain authors
copyright: "2026"
logo: ""
only_build_toc_files: true
exclude_patterns: [_build, .venv, .pytest_cache, .hypothesis, "**.ipynb_checkpoints", README.md,
                   benchmarks, tests, walklib, .ci, assignments, "book/_ext"]

execute:
  # Every notebook runs at every build; an error in any cell fails the build.
  execute_notebooks: force
  allow_errors: false
  timeout: 600
  stderr_output: show

parse:
  myst_enable_extensions: [dollarmath, amsmath, colon_fence, deflist]

sphinx:
  extra_extensions:
    - sphinx_exercise
  config:
    suppress_warnings: ["mystnb.unknown_mime_type"]
    nb_execution_show_tb: true
    nb_execution_raise_on_error: true
    html_show_copyright: false

repository:
  url: https://github.com/walking-on-uneven-terrain/book
  path_to_book: .
  branch: main

html:
  use_repository_button: false
