# A realization of the limiter control (bench/mppic-nolimit.yaml: the implicit packing model's
# limiter off) from another LIGGGHTS packing (solver.seed 5; the control's own run is seed 1).
#   .venv/bin/snakemake -c2 --configfile config/scenes/clusters-small.yaml bench/realizations/nolimit-seed5.yaml
# bench/realizations.py sets it beside the scene's realizations (results/clusters-small-nolimit-seed5/).
scene: clusters-small-nolimit-seed5
solver: {seed: 5, mppic: {limiting: false}}
