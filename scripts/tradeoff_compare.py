"""The tradeoff table, cost-error plot and report page."""

from coarsedrag import tradeoff

tradeoff.compare_stage(snakemake.input, snakemake.config, snakemake.output)
