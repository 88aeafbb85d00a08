#!/usr/bin/python3
"""Occlusion in the Python geometry (vs_nav_sim.geometry: solids, blocks, in_sight,
posters_in_view with a world), on the rooms test_visibility.cpp gives the C++ side
(Simulation::posterCornersInView) — the same answers: a poster behind a partition is not
in view, one in front is, an obstacle below the line of sight hides nothing (3-D), a thin
post before a poster's centre hides it; and every shipped scenario's goal and route
waypoints show exactly one poster, unoccluded."""
import glob
import math
import os
import sys
import unittest

PKG = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
sys.path.insert(0, os.path.join(PKG, "src"))
from vs_nav_sim import geometry, scenario, world  # noqa: E402
from vs_nav_sim.world import Box, Cylinder, Poster, Robot, Wall, World  # noqa: E402


def room(walls=(), obstacles=()):
    """A 7 x 6 m room; two posters side by side on the far wall (x = 6), 1.4 m apart, seen
    wholly from (0, 0) looking along +x: 0 at y = -0.7, 1 at y = +0.7 (test_visibility.cpp's)."""
    poster = dict(image="p.png", yaw_deg=180, width=0.456, height=0.6)
    return World(name="occlusion", robot=Robot(start=[0.0, 0.0, 0.0]),
                 walls=[Wall(start=[-1, -3], end=[6, -3]), Wall(start=[6, -3], end=[6, 3]),
                        Wall(start=[6, 3], end=[-1, 3]), Wall(start=[-1, 3], end=[-1, -3])] + list(walls),
                 posters=[Poster(center=[5.945, -0.7, 0.9], **poster), Poster(center=[5.945, 0.7, 0.9], **poster)],
                 obstacles=list(obstacles))


def seen(w, pose=(0.0, 0.0, 0.0)):
    return [i for i, _, _ in geometry.posters_in_view(w.posters, pose, world=w)]


class Visibility(unittest.TestCase):
    def test_both_posters_in_an_open_room_the_wall_behind_hides_neither(self):
        self.assertEqual(seen(room()), [0, 1])

    def test_a_poster_behind_a_partition_is_not_in_view_the_one_in_front_is(self):
        self.assertEqual(seen(room([Wall(start=[3, 0.15], end=[3, 2.0])])), [0])
        self.assertEqual(seen(room([Wall(start=[3, 0.45], end=[3, 2.0])])), [0])  # two corners hidden
        self.assertEqual(seen(room([Wall(start=[3, 0.65], end=[3, 2.0])])), [0, 1])  # short of the sight lines
        # without the world, the frustum alone (as before): both
        w = room([Wall(start=[3, 0.15], end=[3, 2.0])])
        self.assertEqual([i for i, _, _ in geometry.posters_in_view(w.posters, (0.0, 0.0, 0.0))], [0, 1])
        self.assertEqual(geometry.poster_in_view(w.posters, (0.0, 0.0, 0.0), world=w)[0], 0)

    def test_an_obstacle_below_the_line_of_sight_does_not_occlude(self):
        # the sight line to the bottom corners is 0.75 m up at x = 3
        self.assertEqual(seen(room(obstacles=[Box(center=[3, 0.7], size=[0.4, 1.2, 0.5])])), [0, 1])
        self.assertEqual(seen(room(obstacles=[Box(center=[3, 0.7], size=[0.4, 1.2, 1.0])])), [0])
        self.assertEqual(seen(room([Wall(start=[3, 0.1], end=[3, 1.5], height=0.5)])), [0, 1])
        # a cylinder likewise: low, nothing; tall, the poster behind it
        self.assertEqual(seen(room(obstacles=[Cylinder(center=[3, 0.35], radius=0.3, height=0.5)])), [0, 1])
        self.assertEqual(seen(room(obstacles=[Cylinder(center=[3, 0.35], radius=0.3, height=1.5)])), [0])

    def test_a_thin_post_before_a_posters_centre_hides_it(self):
        w = room(obstacles=[Cylinder(center=[3, 0.35], radius=0.03, height=2.0)])
        self.assertEqual(seen(w), [0])
        solids = geometry.solids(w)
        eye = (0.0, 0.0, 0.9)
        self.assertTrue(all(geometry.in_sight(solids, eye, c) for c in geometry.poster_corners(w.posters[1])))
        self.assertFalse(geometry.in_sight(solids, eye, w.posters[1].center))
        self.assertFalse(geometry.poster_unoccluded(solids, w.posters[1], eye))
        self.assertTrue(geometry.poster_unoccluded(solids, w.posters[0], eye))

    def test_in_sight_is_three_dimensional_and_stops_short(self):
        solids = geometry.solids(room(obstacles=[Box(center=[3, 0], size=[0.4, 0.4, 0.5])]))
        self.assertTrue(geometry.in_sight(solids, (0, 0, 0.9), (5, 0, 0.9)))     # over the box
        self.assertFalse(geometry.in_sight(solids, (0, 0, 0.3), (5, 0, 0.3)))    # through it
        self.assertTrue(geometry.in_sight(solids, (0, 0, 0.3), (2.81, 0, 0.3)))  # 1 cm into it: the margin
        self.assertFalse(geometry.in_sight(solids, (0, 0, 0.3), (2.81, 0, 0.3), margin=0.0))
        self.assertTrue(geometry.in_sight(solids, (0, 0, 0.3), (0.01, 0, 0.3)))
        self.assertFalse(geometry.in_sight(solids, (0, 0, 0.9), (7, 0, 0.9)))    # beyond the far wall
        # a rotated box: the ray along its diagonal's far side
        solids = geometry.solids(room(obstacles=[Box(center=[3, 0], size=[1.0, 0.1, 2.0], yaw_deg=45)]))
        self.assertFalse(geometry.in_sight(solids, (0, 0, 0.9), (5, 0, 0.9)))
        self.assertTrue(geometry.in_sight(solids, (0, 0.6, 0.9), (5, 0.6, 0.9)))  # beside its end (0.39 m)

    def test_a_poster_seen_from_behind_is_not_in_view(self):
        w = room()
        w.posters[0].yaw_deg = 0  # its printed face towards the wall
        self.assertEqual(seen(w), [1])

    def test_findable_with_occlusion(self):
        w = room([Wall(start=[3, -2.9], end=[3, 2.9], height=2.5)])  # a wall across the room
        self.assertTrue(geometry.poster_findable(w.posters, (0.0, 0.0, math.pi)))  # the frustum alone
        self.assertFalse(geometry.poster_findable(w.posters, (0.0, 0.0, math.pi), world=w))
        self.assertTrue(geometry.poster_findable(w.posters, (4.0, 0.0, math.pi), world=w))  # past it

    def test_every_shipped_scenario_shows_one_poster_from_each_place_to_reach(self):
        files = sorted(glob.glob(os.path.join(PKG, "scenarios", "*.yaml")))
        routes = 0
        for f in files:
            s = scenario.load_scenario(f)
            views = scenario.waypoint_views(s)
            self.assertEqual([len(v) for v in views], [1] * len(s.route_poses()), f)
            routes += s.is_route()
        self.assertGreaterEqual(routes, 2)

    def test_the_three_rooms_routes_see_each_rooms_poster_and_no_other(self):
        three = scenario.load_scenario(os.path.join(PKG, "scenarios", "route_three_rooms.yaml"))
        self.assertEqual(scenario.waypoint_views(three), [[0], [1], [2]])
        loop = scenario.load_scenario(os.path.join(PKG, "scenarios", "route_loop.yaml"))
        self.assertEqual(scenario.waypoint_views(loop), [[0], [1], [2], [3], [0]])
        w = world.load_world(loop.world)
        # the next room's poster is out of view from the previous waypoint: behind the robot
        # (it must turn) or behind a partition at every heading (it must pass the door)
        for k in range(len(loop.route) - 1):
            x, y, yaw = loop.route_poses()[k]
            nxt = scenario.waypoint_views(loop)[k + 1][0]
            self.assertNotIn(nxt, seen(w, (x, y, yaw)), "waypoint %d" % k)
        for x, y, hidden in ((8.0, 2.25, 2), (2.0, 6.75, 0)):  # B's place: C east's poster; C west's: A's
            for d in range(0, 360, 2):
                self.assertNotIn(hidden, seen(w, (x, y, math.radians(d))), (x, y, d))
        # each reference shows its poster large: over 200 px wide (the poster ~1.95 m away)
        for x, y, yaw in loop.route_poses():
            i, p, area = geometry.poster_in_view(w.posters, (x, y, yaw), world=w)
            self.assertGreater(area, 40000, (x, y, i))


if __name__ == "__main__":
    import rosunit
    rosunit.unitrun("vs_nav_sim", "visibility", Visibility)
