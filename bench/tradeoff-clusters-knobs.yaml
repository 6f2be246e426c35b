# Overlay for `snakemake tradeoff` on `clusters` with both MP-PIC solver knobs a session here can
# afford: the coarser grid (17 x 17 x 68 cells of 3.88 d_p) and the collision surrogates off
# (MPPICFoam's damping and isotropy models `none`), beside the knobs that reuse the reference's
# snapshots. Each solver knob is a whole run of about the reference's cost (1.5-1.7 h here); the
# smaller box ran against the first run's reference (bench/tradeoff-box-knob.yaml), the DEM twin
# is far beyond this machine (off here: false, null).
#   .venv/bin/snakemake tradeoff -c2 --configfile config/scenes/clusters.yaml bench/tradeoff-clusters-knobs.yaml
tradeoff:
  knobs:
    backend: false
    young_factor: null
    box_factor: null
