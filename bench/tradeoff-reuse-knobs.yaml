# Overlay for `snakemake tradeoff` on a scene whose reference is hours of solver time: only the
# knobs that reuse the reference's snapshots (fewer snapshots, parcel seeds, the recomputed-drag
# convention) stay on; every knob that would run the solver again is off (false or null). For `clusters`
# (52 tau_p, ~4 h on 2 cores) each of those would be another whole run.
#   .venv/bin/snakemake tradeoff -c2 --configfile config/scenes/clusters.yaml bench/tradeoff-reuse-knobs.yaml
tradeoff:
  knobs:
    backend: false
    young_factor: null
    box_factor: null
    cell_factor: null
    mppic_surrogates: false
