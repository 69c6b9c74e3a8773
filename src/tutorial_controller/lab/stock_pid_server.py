"""Benchmark baseline only: a straight rospy port of the chapter's ControllerServer, the stock
SimpleActionServer execute-callback pattern, so that ``bench`` measures its goal-switch latency side
by side with ``ros1.servo.server``'s. Not part of the package's launch files.

``python -m tutorial_controller.lab.stock_pid_server`` (node TutorialServer, action pid_control, the
chapter's topics, the PID law of ``pid.py`` with the chapter's gains, 100 Hz).
"""
import rospy


class StockPidServer(object):
    def __init__(self):
        import actionlib
        from geometry_msgs.msg import Vector3
        from sensor_msgs.msg import JointState
        from std_msgs.msg import Float64
        from tutorial_controller.msg import TutorialAction, TutorialFeedback, TutorialResult
        from tutorial_controller.pid import PidLaw
        self._Float64, self._Vector3 = Float64, Vector3
        self._Feedback, self._Result = TutorialFeedback, TutorialResult
        self.law = PidLaw()
        self.position = 0.0
        self.server = actionlib.SimpleActionServer('pid_control', TutorialAction, self.execute, auto_start=False)
        self.server.start()
        rospy.Subscriber('/sensor/encoder/servo', JointState, self.on_joint_state, queue_size=1)
        self.command_pub = rospy.Publisher('/motor/servo', Float64, queue_size=1)
        self.error_pub = rospy.Publisher('/control/error', Vector3, queue_size=1)

    def on_joint_state(self, msg):
        self.position = msg.position[0]   # unchecked, as the chapter's

    def execute(self, goal):
        rate = rospy.Rate(100)
        last = rospy.get_rostime()
        self.law.reset(self.position)
        while not rospy.is_shutdown():
            now = rospy.get_rostime()
            command = self.law.update(goal.position, self.position, (now - last).to_sec())
            last = now
            self.command_pub.publish(self._Float64(command))
            self.error_pub.publish(self._Vector3(goal.position, self.position, goal.position - self.position))
            self.server.publish_feedback(self._Feedback(position=self.position))
            if self.server.is_preempt_requested():
                self.server.set_preempted(self._Result(ok=False), 'I got Preempted!')
                return
            rate.sleep()
        self.server.set_aborted(self._Result(ok=False), 'I Failed!')


if __name__ == '__main__':
    rospy.init_node('TutorialServer')
    StockPidServer()
    rospy.spin()
