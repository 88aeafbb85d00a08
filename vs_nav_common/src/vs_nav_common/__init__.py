"""vs_nav's shared Python: the reference folder's format (reference.py) and the goal
action's client (goal_client.py)."""
