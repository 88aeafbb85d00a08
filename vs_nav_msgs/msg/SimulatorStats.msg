# Simulator performance, published once per wall-clock second.
std_msgs/Header header
float64 sim_time              # s since the last reset
float64 real_time_factor      # sim seconds per wall second over the last window
float64 render_ms_mean        # mean wall time per rendered image (mono or one stereo view), ms
float64 scan_us_mean          # mean wall time per laser scan (ray cast + noise), microseconds
uint32 images                 # images rendered in the window
uint32 scans                  # scans cast in the window
uint32 collisions             # collisions since the last reset
