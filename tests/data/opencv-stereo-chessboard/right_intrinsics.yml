%YAML 1.2
---
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 542.3549181775013, 0., 328.32422814531884, 0.,
       541.61514372055319, 246.94735030553809, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.28054270147344978, 0.10432117006106363,
       -0.00055817507555372132, 0.001303569937950089,
       -0.023718561543438935 ]
avg_reprojection_error: 0.45863628895171543
