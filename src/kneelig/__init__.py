"""kneelig: posture recovery after a double-leg landing, and the knee ligament's stretch.

A 4-DOF sagittal-plane legs-ligament-thighs-trunk model (Cerda-Lugo, González-Galván and
González) on Pinocchio. Coordinates, units and signs: :mod:`kneelig.coordinates`.

>>> import kneelig
>>> model = kneelig.LandingModel(kneelig.Parameters.paper())
>>> q0, qd0 = kneelig.paper_initial_state()
>>> result = kneelig.simulate(model, q0, qd0, t_end=1.0)
"""

from .anthropometry import Segment, winter_segments
from .contact import BoneContact
from .errors import IntegrationError, KneeligError, ParameterError
from .fit import FitResult, fit
from .impact import Impact, post_impact_velocity
from .landing import simulate_landing
from .ligament import Ligament
from .model import LandingModel
from .muscles import Muscles
from .paper import paper_initial_state
from .parameters import Parameters
from .result import Energies, SimulationResult
from .simulation import METHODS, simulate
from .sweep import sweep
from .torques import Torques
from .urdf import urdf_string, write_urdf

__version__ = "0.1.0"

__all__ = [
    "METHODS",
    "BoneContact",
    "Energies",
    "FitResult",
    "Impact",
    "IntegrationError",
    "KneeligError",
    "LandingModel",
    "Ligament",
    "Muscles",
    "ParameterError",
    "Parameters",
    "Segment",
    "SimulationResult",
    "Torques",
    "__version__",
    "fit",
    "paper_initial_state",
    "post_impact_velocity",
    "simulate",
    "simulate_landing",
    "sweep",
    "urdf_string",
    "winter_segments",
    "write_urdf",
]
