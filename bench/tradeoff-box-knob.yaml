# Overlay for `snakemake tradeoff` on `clusters`: the snapshot-reusing knobs of
# bench/tradeoff-reuse-knobs.yaml plus the smaller box (box_factor 0.75: 48 x 48 x 198 d_p,
# 87,126 particles, the filters that fit it: 1, 3, 5 cells), the cheapest knob that reruns the
# solver (about 1 h on 2 cores by the cost model); the others stay off.
#   .venv/bin/snakemake tradeoff -c2 --configfile config/scenes/clusters.yaml bench/tradeoff-box-knob.yaml
#   .venv/bin/python bench/tradeoff_kappa.py results/clusters --copy bench/figures/clusters_tradeoff \
#       --config config/scenes/clusters.yaml bench/tradeoff-box-knob.yaml
tradeoff:
  knobs:
    backend: false
    young_factor: null
    box_factor: 0.75
    cell_factor: null
    mppic_surrogates: false
