# Python stages (conversion, filtering, figures, report) for `snakemake --sdm conda`.
# Versions match requirements.lock; the coarsedrag library itself is installed from the checkout.
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python=3.11
  - numpy=2.4
  - scipy=1.17
  - h5py=3.16
  - pandas=3.1
  - pyarrow=26
  - pyyaml=6.0
  - jsonschema=4.26
  - matplotlib=3.11
  - pyvista=0.49  # the phi pictures (draw_picture)
  - meshio=5.3
  - numba=0.68
  - pip
  - pip:
      - -e ../
