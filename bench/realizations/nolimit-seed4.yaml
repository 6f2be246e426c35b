# A realization of the limiter control (bench/mppic-nolimit.yaml: the implicit packing model's
# limiter off) from another LIGGGHTS packing (solver.seed 4; the control's own run is seed 1).
#   .venv/bin/snakemake -c2 --configfile config/scenes/clusters-small.yaml bench/realizations/nolimit-seed4.yaml
# bench/realizations.py sets it beside the scene's realizations (results/clusters-small-nolimit-seed4/).
scene: clusters-small-nolimit-seed4
solver: {seed: 4, mppic: {limiting: false}}
