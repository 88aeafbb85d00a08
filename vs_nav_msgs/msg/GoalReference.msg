# A goal's reference, from the navigator (the action's goal) to the landmark detector
# (`landmark/goal`, latched). The detector answers on `landmark/goal_status`.
std_msgs/Header header
uint32 goal_id                # 1, 2, ...: detections, targets and the answer carry it (0: the launch's reference)
sensor_msgs/Image reference
float64[] region              # px, 8 numbers TL TR BR BL; [] = the whole image
float64[] poster_size         # m, [w, h]; [] = not given
