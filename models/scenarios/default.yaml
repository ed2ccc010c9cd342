# Default drake-dmp station: Baxter (base welded at 0.93 m as in Rethink's simulator), a table in
# front of it, the thesis's two cubes (4.5 x 2.8 x 4.5 cm) and a target area, both arms active.
# Every key is optional; see drake_dmp/station/scenario.py for the meaning and defaults
# (plant, simulator and visualization are Drake's MultibodyPlantConfig, SimulatorConfig, VisualizationConfig).
plant:
  time_step: 0.01
  discrete_contact_approximation: lagged
  contact_model: hydroelastic_with_fallback
table:
  size: [0.6, 1.2]
  thickness: 0.04
  height: 0.78
  xy: [0.70, 0.0]
cubes:
  - name: red
    xy: [0.65, 0.10]
    color: [0.85, 0.15, 0.1, 1.0]
  - name: blue
    xy: [0.65, -0.10]
    color: [0.15, 0.35, 0.85, 1.0]
target_area:
  xy: [0.80, -0.35]
  size: [0.15, 0.15]
baxter:
  initial_pose: ready
  active_arms: [left, right]
visualization:
  enable_meshcat_creation: false
logging:
  rate_hz: 50.0
