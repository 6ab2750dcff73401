# A sample of the paper's plan for timing comparisons (docs/results.md, "Experiments"): every table
# and cell of paper.yaml on every 80th scenario of the generated test split (5) and every 20th real
# file (7). `uap experiments scenarios/experiments/paper_sample.yaml --out DIR --jobs 1`; use an
# --out folder of its own (cells are named by suite, not by plan).
base: paper.yaml
experiments:
  suites:
    generated: {every: 80}
    real: {every: 20}
