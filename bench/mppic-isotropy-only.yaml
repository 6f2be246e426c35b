# Control of the collision surrogates: clusters-small with MPPICFoam's stochastic isotropy on and
# its relaxation damping off, nothing else changed (the scene has both on; the tradeoff's
# no_surrogates knob has both off, and stalls in this box). Which of the two makes the
# structures wider and the runs differ more (bench/realizations.py, group "isotropy only")?
#   .venv/bin/snakemake -c2 --configfile config/scenes/clusters-small.yaml bench/mppic-isotropy-only.yaml
# results in results/clusters-small-isotropyonly/; realizations from other packings:
# bench/realizations/isotropyonly-seed*.yaml.
scene: clusters-small-isotropyonly
solver:
  mppic: {damping: none}
