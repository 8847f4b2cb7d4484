"""Interactive microsims, one module per microsim: each a widget the browser draws
(see ``_browser.py``), with a pure response function in Python as its reference."""

from ._view import REGIME_COLORS
from .analog_comparison import AnalogComparison, analog_responses
from .dc_motor import DCMotorSimulator, motor_response
from .msd_simulator import MSDSimulator, msd_response
from .rlc_explorer import RLCExplorer, rlc_step_response

__all__ = ["REGIME_COLORS", "AnalogComparison", "DCMotorSimulator", "MSDSimulator", "RLCExplorer",
           "analog_responses", "motor_response", "msd_response", "rlc_step_response"]
