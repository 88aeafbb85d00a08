# Obstacles extracted from one laser scan (header: the scan's stamp, frame base_link).
std_msgs/Header header
Obstacle[] obstacles
string status          # "ok", or why the list is empty (bad scan, unknown frame, ...)
float64 processing_us  # wall time of the whole pipeline for this scan, microseconds
