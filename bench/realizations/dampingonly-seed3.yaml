# A realization of the damping-only control (bench/mppic-damping-only.yaml: relaxation damping
# on, stochastic isotropy off) from another LIGGGHTS packing (solver.seed 3; the control's own
# run is seed 1).
#   .venv/bin/snakemake -c2 --configfile config/scenes/clusters-small.yaml bench/realizations/dampingonly-seed3.yaml
# bench/realizations.py sets it beside the scene's realizations (results/clusters-small-dampingonly-seed3/).
scene: clusters-small-dampingonly-seed3
solver: {seed: 3, mppic: {isotropy: none}}
