# Grid control of the MP-PIC structures (issue #14: "judge each by the structure it makes at the
# scale of L, not at the grid"): clusters-2l with cells of 5 d_p instead of 3, nothing else
# changed (the same 45 x 45 x 180 d_p box, particles, models, schedule).
#   .venv/bin/snakemake -c2 --configfile config/scenes/clusters-2l.yaml bench/grid-2l-c5.yaml
# results in results/clusters-2l-c5/; bench/grid_dependence.py sets it beside clusters-2l.
scene: clusters-2l-c5
domain:
  cell_dp: 5
