# A realization of the limiter control (bench/mppic-nolimit.yaml: the implicit packing model's
# limiter off) from another LIGGGHTS packing (solver.seed 3; the control's own run is seed 1).
#   .venv/bin/snakemake -c2 --configfile config/scenes/clusters-small.yaml bench/realizations/nolimit-seed3.yaml
# bench/realizations.py sets it beside the scene's realizations (results/clusters-small-nolimit-seed3/).
scene: clusters-small-nolimit-seed3
solver: {seed: 3, mppic: {limiting: false}}
