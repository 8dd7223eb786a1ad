# The feature parameters of the CASIA car's VLP-16 (data/robots/casia_vehicle.yaml names this file for its
# sensor, so collect, classify and features use it without --config). The defaults
# (features/config/features.yaml) are for a 2D lidar tilted at the floor a metre ahead; this sensor's rings
# reach 2.5-15 m from a 0.68 m high roof, so the keys below differ. Every other key keeps its default.
# doc/features.md ("Real data: CASIA VLP-16 kerbs") measures the kerb ranking with exactly these values.
segmentation:
  # VLP-16 range noise is about +-3 cm; on the lowest ring (15 deg down) that is 0.8 cm of height, so a 2 cm
  # split tolerance would cut the road into pieces shorter than the ground rule accepts.
  tolerance: 0.03
ground:
  # A fraction of a degree of body pitch or road grade moves the road at 14 m (ring 6) by several cm: in the
  # shared frames ring 6 meets the road 7 cm below the base plane, and the 5 cm default left whole rings
  # without ground. The kerbs are told by the residual and the step, not by this gate.
  height_tolerance: 0.3
gp:
  # A road surface over metres, not a floor over decimetres: 5 cm of signal over 0.4 m, and the ring's height
  # noise (1 cm) as the GP noise.
  signal_sigma: 0.05
  length_scale: 0.4
  noise_sigma: 0.01
  # That sn already stands for the ring's height noise, so no beam's own share is added on top (gp.beam_noise,
  # doc/features.md "Beam noise in the ground"): the preset's 1.5 cm range noise times a ring's |d_z| (0.05-0.26)
  # would count it twice.
  beam_noise: false
step:
  # 0.4 m, not the car's wheel radius (0.32 m): CASIA's curb label covers a kerb's whole rise, which on these
  # rings spans more arc than the wheel radius; with 0.32 m the single_scan boundary keeps 0.82 of the labelled
  # kerb points instead of 0.90 (doc/svdd.md, "Step window"). 0.4 m is the window the held-back frames checked.
  radius: 0.4
