"""vs_nav_sim's Python: the world file (world.py) and the scenario file (scenario.py) as the
simulator reads them, the worlds' true geometry (geometry.py), the scoring of a navigation run
(scoring.py, no ROS) and the monitor that records and scores a run (monitor.py, rospy)."""
