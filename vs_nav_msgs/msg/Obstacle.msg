# One obstacle seen by the laser, modelled as in thesis §2.3: cluster -> polygonal chain
# (split-and-merge) -> convex chain (2.4) -> cubic B-spline (2.5)-(2.8). All points in the
# ObstacleArray's frame (base_link), z = 0. Chains are in scan order (counter-clockwise
# as seen from the laser); free_side says on which side of them the robot is.
uint32 id                              # index in this scan, in scan order
geometry_msgs/Point[] points           # the cluster's laser points
uint32 first_beam                      # beam index of the first and last point
uint32 last_beam
geometry_msgs/Point[] polygon          # split-and-merge polygonal chain vertices
geometry_msgs/Point[] convex_chain     # convex chain vertices (2.4)
geometry_msgs/Point[] knots            # the spline's interpolated points S_i: the convex vertices plus knots along long edges (knot_spacing)
geometry_msgs/Point[] control_points   # the spline's de Boor points B_i (2.8)
geometry_msgs/Point[] curve            # the spline sampled along its parameter
geometry_msgs/Point closest            # the spline's closest point to base_link's origin
float64 distance                       # m from base_link's origin to `closest`
float64 closest_t                      # spline parameter of `closest`, in [0, segments]
int8 free_side                         # +1: the robot is left of the chains' direction, -1: right
