# A realization of clusters-2l (2 x 2 x 8 v_t^2/g) from another LIGGGHTS packing (solver.seed 6;
# the scene's own run is seed 1): the spread between runs of a box with a kappa.
#   .venv/bin/snakemake -c2 --configfile config/scenes/clusters-2l.yaml bench/realizations/2l-seed6.yaml
# bench/realizations.py sets the realizations side by side (results/clusters-2l-seed6/).
scene: clusters-2l-seed6
solver: {seed: 6}
