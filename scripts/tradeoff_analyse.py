"""Corrections, Delta_f -> infinity limits and kappa of one tradeoff variant."""

import json
from pathlib import Path

from coarsedrag import stages, tradeoff

vcfg = tradeoff.variant_config(snakemake.config, snakemake.params.variant)
tables = json.loads(Path(snakemake.input[0]).read_text())
stages.analyse(
    {case: sorted(Path(p) for p in paths) for case, paths in tables.items()},
    vcfg,
    Path(snakemake.output[0]).parent,
    Path(snakemake.output.summary),
)
