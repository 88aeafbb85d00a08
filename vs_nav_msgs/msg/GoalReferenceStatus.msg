# The landmark detector's answer to a GoalReference (`landmark/goal_status`, latched).
std_msgs/Header header
uint32 goal_id
bool accepted
string reason                 # why refused (unreadable, too small, featureless, region not a convex quad inside it)
uint32 features               # SIFT features in the region
