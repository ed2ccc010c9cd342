"""The DMP method as pure numpy functions (thesis chapter 2, appendix A).

``phase`` (canonical system, time base), ``basis`` (Gaussian basis, banded evaluation),
``dynamics`` (forcing term, transformation system, spatial scalings), ``so3`` (the rotation
formulas of the method), ``rotations`` (conversions and checks on scipy), ``derivatives``
(demonstration derivatives), ``lwr`` (Locally Weighted Regression), ``learn`` (``fit`` and the
presets), ``translation`` / ``orientation`` / ``orientation_log`` / ``rollout`` (integrators),
``primitives`` (the model's parts), ``model`` (the learned model), ``model_file`` (its file),
``trajectory`` (the sampled pose-trajectory type every layer uses).
"""
