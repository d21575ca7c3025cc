format: jb-book
root: book/intro
parts:
  - caption: The model
    numbered: true
    chapters:
      - file: book/step_to_step
      - file: book/optimal_plans
      - file: book/finite_horizons
  - caption: The human data
    numbered: true
    chapters:
      - file: book/human_data
      - file: book/model_vs_human
  - caption: Beyond the paper
    numbered: true
    chapters:
      - file: book/beyond_the_paper
  - caption: Back matter
    chapters:
      - file: book/references
