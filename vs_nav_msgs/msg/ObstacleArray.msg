# Obstacles extracted from one laser scan (header: the scan's stamp, frame base_link).
std_msgs/Header header
Obstacle[] obstacles
geometry_msgs/Point sensor_origin  # m, where the laser was in the header's frame (its rays start there: what it sees through is free)
string status          # "ok", or why the list is empty (bad scan, unknown frame, ...)
float64 processing_us  # wall time of the whole pipeline for this scan, microseconds
