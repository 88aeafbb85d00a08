# a goal's reference (vs_nav_sim render_reference.py): the photograph and the poster's region in it
image: reference.png
region: [212.16, 98.11, 426.84, 98.11, 426.84, 380.89, 212.16, 380.89]
width: 640
height: 480
K: [554.0, 0.0, 319.5, 0.0, 554.0, 239.5, 0.0, 0.0, 1.0]
D: [0.0, 0.0, 0.0, 0.0, 0.0]
distortion_model: plumb_bob
frame_id: camera_optical
stamp: 7.465
rendered_at: {x: 5.0, y: 0.0, yaw: 0.0}
poster_size: [0.558, 0.735]
