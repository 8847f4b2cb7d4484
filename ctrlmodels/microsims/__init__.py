"""Interactive microsims (ipywidgets + matplotlib), one module per microsim."""

from ._view import REGIME_COLORS
from .msd_simulator import MSDSimulator, msd_response
from .rlc_explorer import RLCExplorer, rlc_step_response

__all__ = ["REGIME_COLORS", "MSDSimulator", "RLCExplorer", "msd_response", "rlc_step_response"]
