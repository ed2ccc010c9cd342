"""The DMP method as pure numpy functions (thesis chapter 2, appendix A).

``phase`` (canonical system, time base), ``basis`` (Gaussian basis, banded evaluation),
``dynamics`` (forcing term, transformation system, spatial scalings), ``so3`` (rotations),
``derivatives`` (demonstration derivatives), ``lwr`` (Locally Weighted Regression), ``learn``
(``fit`` and the presets), ``rollout`` (integrators), ``model`` (the learned model and its file).
"""
