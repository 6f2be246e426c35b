# Control of the particle-phase model: clusters-small with the implicit packing model's limiter
# off (applyLimiting no), nothing else changed. With it on (OpenFOAM's MPPIC tutorials, the
# default), the limiter keeps a face's stress correction only where it opposes the mean particle
# flux, which changes the cloud's momentum without passing it to the gas (bench/mppic_momentum.py).
#   .venv/bin/snakemake -c2 --configfile config/scenes/clusters-small.yaml bench/mppic-nolimit.yaml
# results in results/clusters-small-nolimit/; bench/psolid_controls.py sets its case check and
# corrections (bench/figures/clusters-small-nolimit_*) beside the pSolid controls.
scene: clusters-small-nolimit
solver:
  mppic: {limiting: false}
