# A realization of the isotropy-only control (bench/mppic-isotropy-only.yaml: stochastic
# isotropy on, relaxation damping off) from another LIGGGHTS packing (solver.seed 3; the
# control's own run is seed 1).
#   .venv/bin/snakemake -c2 --configfile config/scenes/clusters-small.yaml bench/realizations/isotropyonly-seed3.yaml
# bench/realizations.py sets it beside the scene's realizations (results/clusters-small-isotropyonly-seed3/).
scene: clusters-small-isotropyonly-seed3
solver: {seed: 3, mppic: {damping: none}}
