"""Demonstrations: the type, file formats (CSV, NPZ, ROS bags) and the thesis's built-in demos."""

from .thesis import ThesisCase, thesis_cases, thesis_demo, thesis_function
from .types import Demonstration

__all__ = ["Demonstration", "ThesisCase", "thesis_cases", "thesis_demo", "thesis_function"]
