"""studytool: parametric impact studies of bridges crossed by moving vehicles.

The numeric core: ``ContinuousBeam`` (bridges), ``HighwayVehicle`` and
``SeedLoading`` (vehicles), ``simulate`` (one crossing, returning a
``CrossingResult``).
"""

__version__ = "0.1.0"

from studytool.bridges.beam import ContinuousBeam
from studytool.errors import ModelError, SolverError, StudytoolError
from studytool.parametric import AxleRatios, SeedLoading, simulate
from studytool.solver.results import CrossingResult
from studytool.solver.simulate import Settings
from studytool.vehicles.highway import AxleStart, HighwayVehicle
from studytool.vehicles.suspension import Suspension

__all__ = [
    "AxleRatios",
    "AxleStart",
    "ContinuousBeam",
    "CrossingResult",
    "HighwayVehicle",
    "ModelError",
    "SeedLoading",
    "Settings",
    "SolverError",
    "StudytoolError",
    "Suspension",
    "__version__",
    "simulate",
]
