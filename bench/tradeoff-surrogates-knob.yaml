# Overlay for `snakemake tradeoff` on an MP-PIC scene: the collision surrogates off (MPPICFoam's
# damping and isotropy models `none`) as the one solver knob, beside the knobs that reuse the
# reference's snapshots; the DEM twin, softer contacts, the smaller box and the coarser grid off.
#   .venv/bin/snakemake tradeoff -c2 --configfile config/scenes/clusters-2l.yaml bench/realizations/2l-seed6.yaml bench/tradeoff-surrogates-knob.yaml
tradeoff:
  knobs:
    backend: false
    young_factor: null
    box_factor: null
    cell_factor: null
