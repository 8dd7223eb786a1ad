# The basic 3D obstacle detection on the CASIA VLP-16 frames (../shared/data/casia-curb-vlp16): the keys of
# terrain.yaml (documented there and in doc/terrain3d.md); only what differs from the HDL-64E defaults is set.
organizer:
  # VLP-16: 16 rings, 0.2 deg azimuth at 10 Hz (the vlp16_ring preset); the frames carry the ring.
  rings: 16
  columns: 1800
  ring_source: field

ground:
  # The road lies about 0.68 m below the CASIA frames' origin (data/sensors/casia_vlp16.yaml); the zones keep
  # Patchwork++'s defaults.
  sensor_height: 0.68
