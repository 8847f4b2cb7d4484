"""Interactive microsims (ipywidgets + matplotlib), one module per microsim."""

from .msd_simulator import MSDSimulator, msd_response
from .rlc_explorer import RLCExplorer, rlc_step_response

__all__ = ["MSDSimulator", "RLCExplorer", "msd_response", "rlc_step_response"]
