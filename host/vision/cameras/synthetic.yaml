%YAML:1.0
---
# The synthetic camera of kinsync-vision (docs/vision.md): a 640x480 camera with a 56 degree
# horizontal field of view and a little barrel distortion, 0.5 m from the carry task's bar,
# looking down at it at 53 degrees. OpenCV's calibration layout, plus camera_pose.
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 600., 0., 319.5, 0., 600., 239.5, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.05, 0.01, 0., 0., 0. ]
camera_pose:
   position: [ -0.0015, -0.6427, 0.39915 ]
   rotvec: [ -2.4980915447965089, 0., 0. ]
