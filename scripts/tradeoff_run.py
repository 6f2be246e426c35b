"""Generate, run and convert the cases of one `run` tradeoff variant."""

from pathlib import Path

from coarsedrag import atomic, tradeoff

vcfg = tradeoff.variant_config(snakemake.config, snakemake.params.variant)
with open(snakemake.log[0], "a") as log:
    result = tradeoff.run_variant(
        vcfg,
        Path(snakemake.params.workdir),
        log,
        tasks=int(snakemake.resources.tasks),
        mpi=str(snakemake.resources.mpi),
    )
atomic.write_json(Path(snakemake.output[0]), result)
