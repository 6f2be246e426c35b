# A realization of the isotropy-only control (bench/mppic-isotropy-only.yaml: stochastic
# isotropy on, relaxation damping off) from another LIGGGHTS packing (solver.seed 2; the
# control's own run is seed 1).
#   .venv/bin/snakemake -c2 --configfile config/scenes/clusters-small.yaml bench/realizations/isotropyonly-seed2.yaml
# bench/realizations.py sets it beside the scene's realizations (results/clusters-small-isotropyonly-seed2/).
scene: clusters-small-isotropyonly-seed2
solver: {seed: 2, mppic: {damping: none}}
