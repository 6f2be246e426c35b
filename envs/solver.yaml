# Python side of the solver rules (case generation, run control). The solvers themselves
# (OpenFOAM v1912 DPMFoam/MPPICFoam, LIGGGHTS 3.8, CFDEMcoupling) come from the system
# (Debian: apt install openfoam liggghts) or, on a cluster, from envmodules/apptainer
# (see profiles/slurm/README.md).
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python=3.11
  - numpy=2.4
  - scipy=1.17
  - h5py=3.16
  - pandas=3.1
  - pyyaml=6.0
  - jsonschema=4.26
  - pip
  - pip:
      - -e ../
