"""Corrections, Delta_f -> infinity limits and kappa of one tradeoff variant."""

import json
from pathlib import Path

from coarsedrag import stages, tradeoff

vcfg = tradeoff.variant_config(snakemake.config, snakemake.params.variant)
tables = json.loads(Path(snakemake.input[0]).read_text())
failed = tradeoff.failed_of(tables)
if failed:  # the variant's solver failed: its row in the table says so
    tradeoff.write_failed_analysis(
        [Path(p) for p in snakemake.output[:3]], Path(snakemake.output.summary), failed
    )
else:
    stages.analyse(
        {case: sorted(Path(p) for p in paths) for case, paths in tables.items()},
        vcfg,
        Path(snakemake.output[0]).parent,
        Path(snakemake.output.summary),
    )
