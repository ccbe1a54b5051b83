# The speed check of docs/sweeps.md: 1000 runs of 20 s on the reduced plant (the paper case,
# noise on, seeds 1..1000), to be run with `coop sweep run DIR --jobs 2`.
base: ../fixtures/paper_peeling.yaml
plant: reduced
duration: 20
axes:
  - key: noise.seed
    range: {from: 1, to: 1000}
metrics: [rms.y_error_m, rms.force_error_x_N]
