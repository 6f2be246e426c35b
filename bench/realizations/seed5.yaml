# A realization of clusters-small: the same scene from another LIGGGHTS packing (solver.seed 5;
# the scene's own run is seed 1), so another trajectory of the same chaotic flow.
#   .venv/bin/snakemake -c2 --configfile config/scenes/clusters-small.yaml bench/realizations/seed5.yaml
# bench/realizations.py sets the realizations side by side (results/clusters-small-seed5/).
scene: clusters-small-seed5
solver: {seed: 5}
