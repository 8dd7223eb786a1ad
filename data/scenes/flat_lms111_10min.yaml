# Ten minutes of the flat_lms111 floor with the robot standing still: the memory check of doc/runtime.md
# ("Speed and memory"). 30,000 LMS-111 scans of 541 beams is the longest-lived case for everything a run keeps:
# the predictions file (written scan by scan) and the live footprint health, whose beams a robot that never
# moves never covers.
name: flat_lms111_10min
duration: 600
robot: ../robots/isr_m1.yaml
materials:
  - {name: pvc, bias_offset: 0.004, bias_incidence: 0.006, intensity: 0.6, roughness: 0.0}
floor: {material: pvc}
path:
  waypoints:
    - {x: 0, y: 0, wait: 600}
    - {x: 0, y: 0}
sensor:
  preset: lms111
  noise_sigma: 0.012
  serial: 1111
  mount: {x: 0.3, y: 0.0, z: 0.8030, roll: -0.0052360, pitch: 0.9704031, yaw: 0.0}
