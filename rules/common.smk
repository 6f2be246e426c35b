from pathlib import Path

from snakemake.utils import validate as schema_validate

from coarsedrag import config as cdconfig
from coarsedrag import cost, stages, tradeoff

try:
    config = cdconfig.validate(
        config, source="configuration (config/config.yaml + scene)"
    )
except cdconfig.ConfigError as error:
    raise WorkflowError(str(error)) from None
schema_validate(config, "../config/schema.yaml")

SCENE = config["scene"]
RES = f"results/{SCENE}"
LOGS = f"{RES}/logs"
CASES = {case.name: case for case in cdconfig.cases(config)}
SNAPSHOTS = [f"{k:03d}" for k in range(1, config["schedule"]["snapshots"] + 1)]
BASELINE = {name: stages.baseline_keys(config, case) for name, case in CASES.items()}
ESTIMATES = {name: cost.estimate_case(case, config) for name, case in CASES.items()}
try:
    TRADEOFF = tradeoff.variants(config)
except (cdconfig.ConfigError, tradeoff.TradeoffError) as error:
    raise WorkflowError(str(error)) from None
TRADE = f"{RES}/tradeoff"
MODULES = list(config["cluster"]["modules"])
CONTAINER = config["cluster"]["container"] or None


wildcard_constraints:
    case=r"d[0-9.]+_phi[0-9.]+",
    k=r"[0-9]{3}|b[0-9]{2}",
    chunk=r"[0-9]+",
    variant=r"[a-z0-9_]+",


def get_case_templates():
    return expand(f"{RES}/cases/{{case}}", case=CASES)


def get_runs():
    return expand(f"{RES}/simulate/{{case}}.json", case=CASES)


def get_snapshots(wildcards=None):
    cases = [wildcards.case] if wildcards is not None else CASES
    return expand(f"{RES}/snapshots/{{case}}/{{k}}.h5", case=cases, k=SNAPSHOTS)


def get_snapshot_tables(wildcards):
    return expand(
        f"{RES}/corrections/{{case}}/{{k}}.parquet", case=wildcards.case, k=SNAPSHOTS
    )


def get_case_tables():
    return expand(f"{RES}/corrections/{{case}}.parquet", case=CASES)


def get_all_snapshot_tables():
    return expand(f"{RES}/corrections/{{case}}/{{k}}.parquet", case=CASES, k=SNAPSHOTS)


def get_baseline_tables():
    return [
        f"{RES}/corrections/{case}/{k}.parquet"
        for case, keys in BASELINE.items()
        for k in keys
    ]


GROUPS = sorted({stages.group_name(case.d_p) for case in CASES.values()})
ANALYSIS = [
    f"{RES}/analysis/{name}.csv"
    for name in ("corrections", "extrapolation", "kappa", "baseline")
]

CLOSURE = [f"{RES}/closure/{name}" for name in ("correction.csv", "closure.json")]
# what filter_snapshot depends on: the analysis settings less the `beyond` stage's (changing
# those, or any solver setting, must not re-filter every snapshot)
FILTER_ANALYSIS = {k: v for k, v in config["analysis"].items() if k != "beyond"}
BEYOND = [
    f"{RES}/beyond/{name}"
    for name in ("beyond.json", "two_marker.csv", "two_marker.png", "dynamic_kappa.csv")
]


def get_figures():
    kinds = ["eulerian", "lagrangian", "parcel", "width", "limit"]
    figs = expand(f"{RES}/figures/{{group}}_{{kind}}.png", group=GROUPS, kind=kinds)
    return figs + [f"{RES}/figures/limits.png"]


def get_last_snapshot(wildcards):
    return f"{RES}/snapshots/{wildcards.case}/{SNAPSHOTS[-1]}.h5"


def get_case_name(wildcards):
    return wildcards.case


def get_pictures():
    return expand(f"{RES}/figures/{{case}}_phi.png", case=CASES)


def get_checks():
    return expand(f"{RES}/checks/{{case}}.json", case=CASES)


def get_check_figures():
    return expand(f"{RES}/figures/{{case}}_checks.png", case=CASES)


def get_final_outputs():
    return [f"{RES}/report.html", *CLOSURE, *BEYOND, *get_case_tables()]


def case_setup(wildcards):
    """What a case template is made from, so that a changed schedule, domain or solver
    setting regenerates it (the run directory then resumes or refuses: runner.prepare).
    """
    import json

    keys = ("material", "domain", "schedule", "backend", "solver")
    setup = {k: config[k] for k in keys} | {"case": repr(CASES[wildcards.case])}
    # a setting added later leaves the set-up of existing results as it was at its default
    # (their templates are not regenerated, nor their solver jobs rerun, for it)
    setup["solver"] = {
        k: v
        for k, v in setup["solver"].items()
        if not (k in ADDED_LATER and v == ADDED_LATER[k])
    }
    return json.dumps(setup, sort_keys=True, default=str)


# solver settings added after results existed, with the default that changes nothing
ADDED_LATER = {"sort_parcels": False}


def get_rundir(wildcards):
    return f"{RES}/runs/{wildcards.case}"


def solver_tasks(wildcards):
    return config["solver"]["tasks"]


def get_chunks(wildcards):
    n = ESTIMATES[wildcards.case].chunks
    return [f"{RES}/simulate/{wildcards.case}.chunk{k}.json" for k in range(1, n + 1)]


def get_chunk_inputs(wildcards):
    k = int(wildcards.chunk)
    inputs = [f"{RES}/cases/{wildcards.case}"]
    if k > 1:
        inputs.append(f"{RES}/simulate/{wildcards.case}.chunk{k - 1}.json")
    return inputs


def get_chunk_end(wildcards):
    return ESTIMATES[wildcards.case].chunk_ends[int(wildcards.chunk) - 1]


def solver_runtime(wildcards, attempt):
    """Minutes for one chunk, from the cost model; doubled on each retry."""
    return ESTIMATES[wildcards.case].runtime_min_per_chunk * 2 ** (attempt - 1)


def solver_mem(wildcards, attempt):
    return round(ESTIMATES[wildcards.case].mem_mb_per_task * (1 + 0.5 * (attempt - 1)))


onstart:
    from coarsedrag import scene

    for estimate in ESTIMATES.values():
        logger.info(estimate.describe())
    for warning in scene.warnings(config):
        logger.warning(f"scene {SCENE} ({config['purpose']}): {warning}")


def get_variant(wildcards):
    return wildcards.variant


def get_variant_kind(wildcards):
    return TRADEOFF[wildcards.variant]


def get_variant_dir(wildcards):
    return f"{TRADE}/{wildcards.variant}"


def _subset_size(variant):
    return tradeoff.variant_config(config, variant)["schedule"]["snapshots"]


def get_tradeoff_filter_input(wildcards):
    kind = TRADEOFF[wildcards.variant]
    if kind == "run":
        return [f"{TRADE}/{wildcards.variant}/snapshots.json"]
    if kind == "filter":
        return get_snapshots()
    keep = SNAPSHOTS[: _subset_size(wildcards.variant)]
    return expand(f"{RES}/corrections/{{case}}/{{k}}.parquet", case=CASES, k=keep)


def get_tradeoff_compare_input(wildcards):
    bench = f"{RES}/benchmarks"
    out = {
        "reference": ANALYSIS,
        "ref_generate": expand(f"{bench}/cases/{{case}}.tsv", case=CASES),
        "ref_run": [
            f"{bench}/simulate/{case}.chunk{k}.tsv"
            for case in CASES
            for k in range(1, ESTIMATES[case].chunks + 1)
        ],
        "ref_convert": expand(
            f"{bench}/snapshots/{{case}}/{{k}}.tsv", case=CASES, k=SNAPSHOTS
        ),
        "ref_filter": expand(
            f"{bench}/corrections/{{case}}/{{k}}.tsv", case=CASES, k=SNAPSHOTS
        ),
    }
    for name in TRADEOFF:
        out[f"analysis_{name}"] = f"{TRADE}/{name}/analysis/kappa.csv"
        out[f"summary_{name}"] = f"{TRADE}/{name}/summary.json"
        out[f"filter_{name}"] = f"{TRADE}/{name}/benchmarks/filter.tsv"
        if TRADEOFF[name] == "run":
            out[f"run_{name}"] = f"{TRADE}/{name}/benchmarks/run.tsv"
    return out
