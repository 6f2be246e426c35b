# coarsedrag: fine CFD-DEM of periodic fluidized suspensions -> filtered drag corrections.
# Stages (each also a target): cases, simulate, snapshots, corrections, figures, report;
# and `tradeoff` (speed against accuracy, one knob at a time against the scene).
import os

from snakemake.utils import min_version

min_version("9.0")


configfile: os.path.join(workflow.basedir, "config", "config.yaml")


include: "rules/common.smk"
include: "rules/cases.smk"
include: "rules/simulate.smk"
include: "rules/snapshots.smk"
include: "rules/corrections.smk"
include: "rules/figures.smk"
include: "rules/tradeoff.smk"


rule all:
    default_target: True
    input:
        get_final_outputs(),
