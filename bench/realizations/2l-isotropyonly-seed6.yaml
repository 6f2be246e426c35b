# clusters-2l from LIGGGHTS packing seed 6 (bench/realizations/2l-seed6.yaml) with MPPICFoam's
# stochastic isotropy on and its relaxation damping off (bench/mppic-isotropy-only.yaml's control
# in the 2 L box).
#   .venv/bin/snakemake -c2 --configfile config/scenes/clusters-2l.yaml bench/realizations/2l-isotropyonly-seed6.yaml
# bench/realizations.py sets it beside the seeds with both surrogates and with neither.
scene: clusters-2l-isotropyonly-seed6
solver: {seed: 6, mppic: {damping: none}}
