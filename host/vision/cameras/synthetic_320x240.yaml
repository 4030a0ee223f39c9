%YAML:1.0
---
# The rig's synthetic camera (tests/hil/vision_common.sh, docs/rig.md): host/vision/cameras/
# synthetic.yaml at half the resolution, the same field of view, distortion and pose. In the rig's
# TCG guest a 640x480 frame takes ~85 ms to render and detect; this one less than half of that.
image_width: 320
image_height: 240
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 300., 0., 159.5, 0., 300., 119.5, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.05, 0.01, 0., 0., 0. ]
camera_pose:
   position: [ -0.0015, -0.6427, 0.39915 ]
   rotvec: [ -2.4980915447965089, 0., 0. ]
