# One thesis cube in front of the left arm and a target area to its right (push-one, pick-place).
plant:
  time_step: 0.01
  discrete_contact_approximation: lagged
  contact_model: hydroelastic_with_fallback
table:
  size: [0.6, 1.2]
  height: 0.78
  xy: [0.70, 0.0]
cubes:
  - name: red
    xy: [0.62, 0.15]
    color: [0.85, 0.15, 0.1, 1.0]
target_area:
  xy: [0.62, -0.15]
  size: [0.15, 0.15]
baxter:
  initial_pose: ready
  active_arms: [left]
