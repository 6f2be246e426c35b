# Overlay for `snakemake tradeoff` on an MP-PIC scene whose reference is MP-PIC: the knobs
# that would leave MP-PIC (backend) or do nothing for it (Young's modulus: no contacts) off.
#   .venv/bin/snakemake tradeoff -c2 --configfile config/scenes/clusters-small.yaml bench/tradeoff-mppic-knobs.yaml
tradeoff:
  knobs:
    backend: false
    young_factor: 1
