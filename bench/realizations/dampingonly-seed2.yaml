# A realization of the damping-only control (bench/mppic-damping-only.yaml: relaxation damping
# on, stochastic isotropy off) from another LIGGGHTS packing (solver.seed 2; the control's own
# run is seed 1).
#   .venv/bin/snakemake -c2 --configfile config/scenes/clusters-small.yaml bench/realizations/dampingonly-seed2.yaml
# bench/realizations.py sets it beside the scene's realizations (results/clusters-small-dampingonly-seed2/).
scene: clusters-small-dampingonly-seed2
solver: {seed: 2, mppic: {isotropy: none}}
