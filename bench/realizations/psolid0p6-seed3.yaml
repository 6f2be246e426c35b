# A realization of the pSolid 0.6 Pa control (bench/mppic-psolid0p6.yaml: the stress that meets
# DEM's 9 d_p correction in this box) from another LIGGGHTS packing (solver.seed 3; the
# control's own run is seed 1).
#   .venv/bin/snakemake -c2 --configfile config/scenes/clusters-small.yaml bench/realizations/psolid0p6-seed3.yaml
# bench/realizations.py sets it beside the scene's realizations (results/clusters-small-psolid0p6-seed3/).
scene: clusters-small-psolid0p6-seed3
solver: {seed: 3, mppic: {p_solid: 0.6}}
