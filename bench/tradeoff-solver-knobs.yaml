# Overlay for `snakemake tradeoff` on `clusters` that adds the coarser grid (17 x 17 x 68 cells
# of 3.88 d_p, the same 219,631 particles) to the snapshot-reusing knobs: the one solver knob a
# session here can afford beside them. The smaller box ran against the first run's reference
# (bench/tradeoff-box-knob.yaml); the MPPIC surrogates off would be another whole run of the
# reference's cost, the DEM twin far more (off here: false, null).
#   .venv/bin/snakemake tradeoff -c2 --configfile config/scenes/clusters.yaml bench/tradeoff-solver-knobs.yaml
tradeoff:
  knobs:
    backend: false
    young_factor: null
    box_factor: null
    mppic_surrogates: false
