"""The cost model's estimate of every case of the scene, as a table."""

from pathlib import Path

from coarsedrag import cost

cost.write_table(snakemake.config, Path(snakemake.output[0]))
