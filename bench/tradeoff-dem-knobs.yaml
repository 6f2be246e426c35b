# Overlay for `snakemake tradeoff` on a DEM scene whose reference must not be rerun at full
# DEM cost: the knobs that run DPMFoam again at about the reference's cost (a coarser grid:
# DEM's cost is in its collisions, not its cells; a smaller box or softer contacts: 0.4-0.5x)
# are off (null); what stays is the MP-PIC twin (backend) and the knobs that reuse the
# reference's snapshots (fewer snapshots, parcel seeds, the recomputed-drag convention).
#   .venv/bin/snakemake tradeoff -c2 --configfile config/scenes/clusters-dem.yaml bench/tradeoff-dem-knobs.yaml
tradeoff:
  knobs:
    backend: true
    young_factor: null
    box_factor: null
    cell_factor: null
