"""coarsedrag: filtered drag corrections from fine CFD-DEM of periodic fluidized suspensions."""

__version__ = "0.1.0"
