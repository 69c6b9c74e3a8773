"""The ROS 1 Foxglove bridge advertises its channels from types known in advance (bridge.channels.ros1_types):
every watched topic has one, and it is the type the product's own nodes publish there."""
import pytest
import roslib.message

from tutorial_controller.bridge import channels


@pytest.mark.parametrize('controller', ['pid', 'fuzzy', 'air2'])
def test_every_watched_topic_has_a_ros1_type_this_machine_knows(controller):
    typed = channels.ros1_types(controller)
    assert [topic for topic, _ in typed] == channels.watched(controller, 1)
    for topic, typename in typed:
        msg_class = roslib.message.get_message_class(typename)
        assert msg_class is not None, (topic, typename)
        assert msg_class._type == typename and msg_class._full_text


def test_the_action_feedback_types_are_the_servers_actions():
    from tutorial_controller.msg import FuzzyControlActionFeedback, MotionControlActionFeedback, TutorialActionFeedback
    assert dict(channels.ros1_types('pid'))['/pid_control/feedback'] == TutorialActionFeedback._type
    assert dict(channels.ros1_types('fuzzy'))['/fuzzy_control/feedback'] == FuzzyControlActionFeedback._type
    assert dict(channels.ros1_types('air2'))['air2_control/feedback'] == MotionControlActionFeedback._type
