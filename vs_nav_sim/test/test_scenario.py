#!/usr/bin/python3
"""A whole navigation run in the simulator, scored by nav_monitor against the ground truth.

Private parameters: scenario (file), expect (success | failed | stop), fault (FAULT[,FAULT...],
optional), need_avoidance, need_recovery (bool), stop_reason (text the navigator must give
when expect is stop or failed), size_source (what the tracker must end up using for the
poster's size: given | measured | "given, corrected by the measurement"; checked when set),
max_position_error (m, 0.10) and max_heading_error_deg (5.0): a success's bounds.
  success: GOAL_REACHED within those bounds by the truth, no collision, every behaviour
           change with a cause, the robot stopped at the end;
  stop:    after the fault the navigator commands zero within 0.5 s saying what is missing,
           and the robot stands still within 0.5 s plus its braking time;
  failed:  FAILED with the cause, the robot stopped, nothing hit.
"""
import math
import os
import unittest

import rospy
import rostest
from vs_nav_sim.monitor import Monitor
from vs_nav_sim.scenario import fault as parse_fault, load_scenario

MAX_ACC_V = 0.8  # m/s^2, the navigator's braking (safety/acc_v; the simulator's base allows 1.0)


class Scenario(unittest.TestCase):
    def test_scenario(self):
        rospy.init_node("test_scenario")
        path = rospy.get_param("~scenario")
        expect = rospy.get_param("~expect", "success")
        fault = rospy.get_param("~fault", "")
        sc = load_scenario(path)
        faults = []
        timeout = sc.timeout_s
        if fault:
            faults = [parse_fault(f) for f in fault.split(",")]
            timeout = faults[-1][1] + 4.0
        m = Monitor(sc.world, sc.goal_pose(), timeout, faults=faults, route=sc.route)
        r = m.run()
        timeline = "\n".join("  %7.2f %s" % (e["t"], e["text"]) for e in r["events"])
        rospy.loginfo("%s: %s, final error %.3f m %.2f deg, clearance %.3f m\n%s", os.path.basename(path),
                      r["behaviour"], r["final_position_error"], r["final_heading_error_deg"], r["min_clearance"],
                      timeline)
        self.assertFalse(r["collision"], "collided with %s\n%s" % (r["collisions"], timeline))
        for e in r["events"]:
            if e["kind"] == "transition":
                self.assertRegex(e["text"], r"^[A-Z_]+ -> [A-Z_]+: .+")
        last = m.last_state
        self.assertIsNotNone(last, "no navigator state")
        # what the navigator said last, for a failure's message
        st = m.record.states
        said = "navigator: %d states, last at %.2f s: %s, controller %s, missing '%s', cmd %.2f %.2f, robot (%.2f, %.2f)" % (
            len(st), st[-1][0] if st else -1, last.behaviour, last.controller, last.missing, last.cmd.linear.x,
            last.cmd.angular.z, last.robot.x, last.robot.y)
        if sc.is_route() and expect == "success":
            # every waypoint in order by the ground truth at its hand-over (stop: 10 cm / 5 deg;
            # pass: within its switch distance), no collision
            legs = "\n".join("  waypoint %d %s: reached %s at %s s, error %s m %s deg, losses %d, searches %d" % (
                k, g["mode"], g["reached"], g["handover_t"], g["position_error"], g["heading_error_deg"], g["losses"],
                g["searches"]) for k, g in enumerate(r["route"]))
            self.assertEqual(r["waypoints_reached"], r["waypoints"], "%s\n%s\n%s" % (r["route_failure"], legs, timeline))
            self.assertTrue(r["success"], "%s\n%s\n%s" % (r["route_failure"], legs, timeline))
            self.assertEqual(r["behaviour"], "GOAL_REACHED", timeline)
            for g in r["route"]:
                if g["mode"] == "stop":
                    self.assertLess(g["position_error"], rospy.get_param("~max_position_error", 0.10), legs)
                    self.assertLess(g["heading_error_deg"], rospy.get_param("~max_heading_error_deg", 5.0), legs)
            if rospy.get_param("~need_leg", False):
                self.assertTrue(any("ODOMETRIC_LEG -> " in e["text"] for e in r["events"]), timeline)
            self.assertEqual(last.cmd.linear.x, 0.0)
            return
        if expect == "success":
            self.assertEqual(r["behaviour"], "GOAL_REACHED", "%s\n%s\n%s\nthe navigator's last states:\n%s" % (
                r["failure"], said, timeline, "\n".join(m.trace[-40:])))
            self.assertLess(r["final_position_error"], rospy.get_param("~max_position_error", 0.10), timeline)
            self.assertLess(r["final_heading_error_deg"], rospy.get_param("~max_heading_error_deg", 5.0), timeline)
            self.assertTrue(r["success"])
            self.assertEqual(last.cmd.linear.x, 0.0)
            size_source = rospy.get_param("~size_source", "")
            if size_source:
                self.assertEqual(r["size_source"], size_source, timeline)
                said = [e for e in r["events"] if e["kind"] == "poster size" and size_source in e["text"]]
                self.assertTrue(said, "the size's source was never said\n" + timeline)
            if rospy.get_param("~need_avoidance", False):
                self.assertTrue(any("-> COLLISION_AVOIDANCE" in e["text"] for e in r["events"]), timeline)
            if rospy.get_param("~need_recovery", False):
                self.assertGreaterEqual(r["target_losses"], 1, "the poster was never lost\n" + timeline)
                self.assertEqual(r["recoveries"], r["target_losses"], "a loss was not recovered\n" + timeline)
                # the tracker estimated the lost poster from the motion (3.31), and where a
                # re-detection scored it, within a tenth of the image's width
                self.assertGreaterEqual(r["estimated_losses"], 1, "the lost poster was never estimated\n" + timeline)
                for e in r["recovery_errors_px"]:
                    self.assertLess(e, 64.0, "estimate vs re-detection %s px\n%s" % (r["recovery_errors_px"], timeline))
        elif expect == "stop":
            # each fault in turn: the stop commanded within 0.5 s naming what is missing; a
            # fault that ends, the robot driving again after it; the last, standing still
            reasons = rospy.get_param("~stop_reason").split(",")
            injected = [e["t"] for e in r["events"] if e["kind"] == "fault"]
            self.assertEqual(len(injected), len(faults), "faults injected: %s\n%s" % (injected, timeline))
            for k, (fault_t, reason) in enumerate(zip(injected, reasons)):
                stops = [e for e in r["events"] if e["kind"] == "missing" and reason in e["text"] and e["t"] >= fault_t]
                self.assertTrue(stops, "the navigator never said '%s' was missing\n%s" % (reason, timeline))
                self.assertLessEqual(stops[0]["t"] - fault_t, 0.5, timeline)
                rospy.loginfo("fault %s: stop commanded after %.2f s", faults[k][0], stops[0]["t"] - fault_t)
                if k + 1 < len(faults):
                    ends = fault_t + float(faults[k][0].rsplit("+", 1)[1])
                    moving = [p for a, p in zip(r["gt_path"], r["gt_path"][1:])
                              if ends < p[0] < injected[k + 1] and math.hypot(p[1] - a[1], p[2] - a[2]) > 0.005]
                    self.assertTrue(moving, "the robot did not drive again after %s ended\n%s" % (faults[k][0], timeline))
            self.assertIn(reasons[-1], last.missing)
            self.assertEqual(last.cmd.linear.x, 0.0)
            self.assertEqual(last.cmd.angular.z, 0.0)
            # standing still after the last: 0.5 s to notice, then braking from the speed it had
            after = [p for p in r["gt_path"] if p[0] >= injected[-1]]
            still = next((b[0] - injected[-1] for i, b in enumerate(after[1:], 1)
                          if all(math.hypot(q[1] - p[1], q[2] - p[2]) < 0.002 for p, q in zip(after[i:], after[i + 1:]))),
                         None)
            self.assertIsNotNone(still, "the robot kept moving\n" + timeline)
            self.assertLessEqual(still, 0.5 + 0.7 / MAX_ACC_V + 0.2, timeline)
            rospy.loginfo("standing still %.2f s after the last fault", still)
        elif expect == "failed":
            self.assertEqual(r["behaviour"], "FAILED", timeline)
            self.assertIn(rospy.get_param("~stop_reason"), r["failure"], timeline)
            self.assertEqual(last.cmd.linear.x, 0.0)
            self.assertEqual(last.cmd.angular.z, 0.0)
            self.assertLess(r["path_length"], 0.05, "a failed search must not drive anywhere\n" + timeline)
        else:
            self.fail("unknown ~expect '%s'" % expect)


if __name__ == "__main__":
    rostest.rosrun("vs_nav_sim", "scenario", Scenario)
