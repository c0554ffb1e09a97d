from . import core as core
from . import mdp as mdp
from . import planner as planner

__version__: str
__commit__: str
