"""The DMP as Drake systems (thesis 2.1, appendix A), built on the formulas of :mod:`drake_dmp.dmp`.

* :mod:`.canonical` - ``CanonicalSystem``: phase ``x`` (2.3/2.5), optional phase stopping;
* :mod:`.forcing` - ``ForcingTerm``: ``F(x)`` (2.4/2.11/2.15/2.19) with the goal-dependent
  scaling cached;
* :mod:`.transformation` - ``TransformationSystem``: translation (2.3/2.12, update 2.13);
* :mod:`.rotation` - ``RotationalTransformationSystem`` on SO(3) (2.14-2.23, Ude et al. 2014) and
  ``EulerAxesCombiner`` for the per-axis variant;
* :mod:`.pose` - ``PoseAssembler``: ``X_WE`` (RigidTransform) and ``V_WE`` (SpatialVelocity);
* :mod:`.exact` - the exact fixed step (``step="exact"``) in C++: the linear parts, forcing tables,
  the stopped phase and the goal's scaling;
* :mod:`.builder` - ``build_dmp_diagram(model, ...)`` -> ``DmpDiagram`` with dotted ports;
* :mod:`.simulate` - ``simulate_dmp(model or diagram, ...)`` -> the model's ``Trajectory``.

Every system runs continuous (any Drake integrator) or, with ``time_step``, as the thesis's
fixed-step update (see :mod:`.common`) or the exact step of :mod:`.exact`.
"""
