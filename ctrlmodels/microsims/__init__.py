"""Interactive microsims (ipywidgets + matplotlib), one module per microsim."""

from .rlc_explorer import RLCExplorer, rlc_step_response

__all__ = ["RLCExplorer", "rlc_step_response"]
