# clusters-2l from LIGGGHTS packing seed 4 (bench/realizations/2l-seed4.yaml) with MPPICFoam's
# relaxation damping on and its stochastic isotropy off (bench/mppic-damping-only.yaml's control
# in the 2 L box).
#   .venv/bin/snakemake -c2 --configfile config/scenes/clusters-2l.yaml bench/realizations/2l-dampingonly-seed4.yaml
# bench/realizations.py sets it beside the seeds with both surrogates and with neither.
scene: clusters-2l-dampingonly-seed4
solver: {seed: 4, mppic: {isotropy: none}}
