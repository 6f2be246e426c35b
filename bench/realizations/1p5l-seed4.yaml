# clusters-small in a box 1.6 v_t^2/g across (36 x 36 x 144 d_p, 12 x 12 x 48 cells of 3 d_p),
# from packing seed 4, to 40 tau_p (20 snapshots after the same 20 tau_p of warm-up): does
# its start-up end where the rule fitted to the 1, 2 and 3 L boxes (10 + 10 tau_p per L
# across, scene.startup_tau) puts it, about 26 tau_p? (bench/startup_transient.py)
#   .venv/bin/snakemake -c2 simulate --configfile config/scenes/clusters-small.yaml bench/realizations/1p5l-seed4.yaml
scene: clusters-1p5l-seed4
domain: {size_dp: [36, 36, 144]}
solver: {seed: 4}
schedule: {snapshots: 20}
