# A control of the restarts: clusters-small restarted every 200 fluid steps from its last write
# with its parcels put in cell order (solver.restart_every, solver.sort_parcels: the settings of
# clusters, clusters-2l and clusters-fr88), from LIGGGHTS packing seed 4. A restart should not
# change the flow's statistics; bench/realizations.py sets these runs beside the scene's own
# realizations (one leg each).
#   .venv/bin/snakemake -c2 --configfile config/scenes/clusters-small.yaml bench/realizations/restart-seed4.yaml
scene: clusters-small-restart-seed4
solver: {seed: 4, restart_every: 200, sort_parcels: true}
