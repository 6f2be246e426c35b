# Grid control of the MP-PIC structures (issue #14: "judge each by the structure it makes at the
# scale of L, not at the grid"): clusters-small (the make-run scene) with cells of 4.8 d_p
# instead of 3, nothing else changed but the filters that fit the box.
#   .venv/bin/snakemake -c2 --configfile config/scenes/clusters-small.yaml bench/grid-small-c4p8.yaml
# results in results/clusters-small-c4p8/; bench/grid_dependence.py sets it beside clusters-small.
scene: clusters-small-c4p8
domain:
  cell_dp: 4.8
analysis:
  filter_cells: [1, 3]
