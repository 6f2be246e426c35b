# clusters-small from packing seed 2 (as seed2.yaml) run on to 50 tau_p (30 snapshots, 1 tau_p
# apart, after the same 20 tau_p of warm-up): does the 1 L box's start-up end by 20 tau_p, or
# does its heterogeneity creep on past the 30 tau_p the scene's runs reach
# (bench/startup_transient.py)?
#   .venv/bin/snakemake -c2 simulate --configfile config/scenes/clusters-small.yaml bench/realizations/long-seed2.yaml
scene: clusters-small-long-seed2
solver: {seed: 2}
schedule: {snapshots: 30}
