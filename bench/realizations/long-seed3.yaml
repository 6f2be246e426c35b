# clusters-small from packing seed 3 (as seed3.yaml) run on to 50 tau_p (30 snapshots, 1 tau_p
# apart, after the same 20 tau_p of warm-up): does the 1 L box's start-up end by 20 tau_p, or
# does its heterogeneity creep on past the 30 tau_p the scene's runs reach
# (bench/startup_transient.py)?
#   .venv/bin/snakemake -c2 simulate --configfile config/scenes/clusters-small.yaml bench/realizations/long-seed3.yaml
scene: clusters-small-long-seed3
solver: {seed: 3}
schedule: {snapshots: 30}
