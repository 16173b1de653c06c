"""Running the model: the driver around the compiled integrator, the result file and its schema."""
from .result import Result, load_result
from .driver import simulate

__all__ = ["Result", "load_result", "simulate"]
