"""The control thread of the action servers: idle while no goal runs, a fixed rate of ROS time while one does.

``run_control_loop`` sleeps on a condition while ``active()`` is false (no CPU, no Rate ticking), starts a
fresh ``rospy.Rate`` when a goal arrives (the goal callback has already sent that period's command), calls
``step()`` under ``lock`` once per period, and hands a ROS time jump back (a simulator restart; rospy's
Rate raises on it) to ``time_jumped(now)`` instead of dying. It returns at shutdown.
"""
import rospy


def run_control_loop(lock, wake, rate_hz, active, shutting_down, step, time_jumped):
    """``wake``: a ``threading.Condition`` on ``lock``, notified when a goal starts or at shutdown;
    ``active()``, ``shutting_down()``: read under ``lock``; ``step()``: one control step, under ``lock``."""
    rate = None
    while not rospy.is_shutdown():
        with lock:
            while not active() and not shutting_down():
                wake.wait()
                rate = None
            if shutting_down():
                return
            if rate is None:
                rate = rospy.Rate(rate_hz)
        try:
            rate.sleep()
        except rospy.ROSTimeMovedBackwardsException:
            time_jumped(rospy.get_rostime())
            rate = None
            continue
        except rospy.ROSInterruptException:
            return
        with lock:
            if active() and not shutting_down():
                step()
