# Defaults of the LandmarkDetector nodelet (private parameters). Units in brackets.
reference_from_simulator: true  # render the reference at reference_pose with the simulator
reference_image: ""             # or: a file with the goal's reference image
reference_pose: [5.0, 0.0, 0.0] # [m, m, rad] goal pose in map (thesis world)
render_service: /simulator/render_camera
poster_size: []                 # [m, m] the poster's printed width and height, as the goal gives them; [] = not given (measured from the motion)
region: []                      # [px] 8 numbers u0 v0 .. u3 v3 (TL TR BR BL); [] = the poster the simulator reports in the reference view, else the whole image
method: 2pt                     # 2pt (constrained RANSAC, thesis 1.38-1.46) or 4pt (cv::findHomography)
feature: sift                   # the local feature: sift (the thesis's), orb, brisk, akaze, kaze, mser_sift (./vsnav bench features compares them)
max_features: 1500              # [-] keypoints per image (SIFT, ORB)
keypoint_grid: 0                # [cells a side] the cap spread over a grid (0: the strongest overall; 4 holds a lower cap against clutter, at a cost)
ratio: 0.8                      # [-] ratio test
ransac:
  max_iterations: 2000          # [-] hypothesis budget
  confidence: 0.995             # [-] p of (1.37)
  threshold: 3.0                # [px] transfer error of an inlier
min_inliers: 8                  # [-] a detection on this many inliers stands on them alone
verify:                         # a detection on fewer inliers stands only if the poster's appearance confirms it
  min_inliers: 5                # [-] at least this many (= min_inliers: never on fewer)
  min_ncc: 0.5                  # [-] ZNCC of the image warped back by G with the reference region, at the poster's resolution
refine:                         # a found detection's G refined by ESM against the reference region (sub-pixel corners)
  enabled: true
  max_shift: 0.25               # [-] of the poster's size in the image: ESM's result is refused (RANSAC's G kept) if it moved a corner further, or if the appearance's NCC dropped
coarse_first: true              # search the image at half resolution first (a quarter of the features' cost), the full image when that finds nothing; needs refine/enabled
min_area: 400.0                 # [px^2] smallest accepted image of the poster
continuous: false               # detect every frame (true) or when asked (false)
camera_rectified: false         # the camera topic is image_rect (image_proc): P used as it comes; false: a raw image with distortion is undistorted (maps computed once)
image_transport: raw            # raw or compressed (camera/image_raw/compressed, JPEG/PNG: a camera on another machine)
