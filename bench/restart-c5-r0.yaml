# Restarts for the cost, in the workflow (bench/restart_cost.py copy/workflow): the 5 d_p grid
# control (bench/grid-2l-c5.yaml's set-up) with solver.restart_every 0; run one after the other:
#   .venv/bin/snakemake --profile profiles/local --cores 2 \
#     results/clusters-2l-c5-r0/simulate/d50_phi0.100.json \
#     --configfile config/scenes/clusters-2l.yaml bench/restart-c5-r0.yaml
scene: clusters-2l-c5-r0
domain:
  cell_dp: 5
solver:
  restart_every: 0
