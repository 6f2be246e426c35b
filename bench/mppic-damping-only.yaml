# Control of the collision surrogates: clusters-small with MPPICFoam's relaxation damping on and
# its stochastic isotropy off, nothing else changed (the scene has both on; the tradeoff's
# no_surrogates knob has both off, and stalls in this box). Which of the two makes the
# structures wider and the runs differ more (bench/realizations.py, group "damping only")?
#   .venv/bin/snakemake -c2 --configfile config/scenes/clusters-small.yaml bench/mppic-damping-only.yaml
# results in results/clusters-small-dampingonly/; realizations from other packings:
# bench/realizations/dampingonly-seed*.yaml.
scene: clusters-small-dampingonly
solver:
  mppic: {isotropy: none}
