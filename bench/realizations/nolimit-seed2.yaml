# A realization of the limiter control (bench/mppic-nolimit.yaml: the implicit packing model's
# limiter off) from another LIGGGHTS packing (solver.seed 2; the control's own run is seed 1).
#   .venv/bin/snakemake -c2 --configfile config/scenes/clusters-small.yaml bench/realizations/nolimit-seed2.yaml
# bench/realizations.py sets it beside the scene's realizations (results/clusters-small-nolimit-seed2/).
scene: clusters-small-nolimit-seed2
solver: {seed: 2, mppic: {limiting: false}}
