# A realization of clusters-small: the same scene from another LIGGGHTS packing (solver.seed 9;
# the scene's own run is seed 1), so another trajectory of the same chaotic flow.
#   .venv/bin/snakemake -c2 --configfile config/scenes/clusters-small.yaml bench/realizations/seed9.yaml
# bench/realizations.py sets the realizations side by side (results/clusters-small-seed9/).
scene: clusters-small-seed9
solver: {seed: 9}
