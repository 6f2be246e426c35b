# Control of the particle-phase model (issue: "judge each by the structure it makes"):
# clusters-small with HarrisCrighton pSolid 0.3 Pa instead of 0.1 Pa, nothing else changed.
#   .venv/bin/snakemake -c2 --configfile config/scenes/clusters-small.yaml bench/mppic-psolid0p3.yaml
# results in results/clusters-small-psolid0p3/; the README's "Clusters with MP-PIC" quotes its
# case check (bench/figures/clusters-small-psolid0p3_d50_phi0.100.json).
scene: clusters-small-psolid0p3
solver:
  mppic: {p_solid: 0.3}
