# clusters-2l-seed5 run on to 50 tau_p (30 snapshots, 1 tau_p apart, after the same 20 tau_p of
# warm-up): does a run's domain-mean slip, and with it its kappa, drift over a window three
# times the scene's (the seeds' slips spread 2.45-3.01 over 20-30 tau_p)?
#   cp -al results/clusters-2l-seed5 results/clusters-2l-long-seed5   # resume, not rerun
#   .venv/bin/snakemake -c2 --configfile config/scenes/clusters-2l.yaml bench/realizations/2l-long-seed5.yaml
scene: clusters-2l-long-seed5
solver: {seed: 5}
schedule: {snapshots: 30}
