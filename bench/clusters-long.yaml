# The `clusters` box run long enough to show whether its heterogeneity saturates (issue:
# "saturated heterogeneity series"): 28 tau_p of warm-up (the committed 20 + 10 run was still
# rising at 30 tau_p), OpenFOAM's adjustable step at maxCo 0.5 (the fixed step reached
# Courant 1.09), restart chunks of under 45 min so that a session can stop between them and
# the next resume (the drive is corrected at each restart):
#   .venv/bin/snakemake --profile profiles/local --cores 2 \
#       --configfile config/scenes/clusters.yaml bench/clusters-long.yaml
# Same scene name: results in results/clusters/ (the committed bench/figures/clusters_* are the
# 20 + 10 run's until this one has finished and config/scenes/clusters.yaml takes its settings).
scene: clusters
schedule:
  warmup_tau: 28
solver:
  max_courant: 0.5
cost:
  max_runtime_h: 0.75
