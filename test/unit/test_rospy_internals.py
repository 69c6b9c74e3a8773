"""Every private rospy/actionlib attribute the package relies on exists in the installed versions
(``ros.rospy_internals.REQUIRED``), so an upgrade that drops one fails here, in seconds, instead of switching
a feature (the stall guard, the clock take-over, time-jump handling) off at run time."""
from tutorial_controller.ros import rospy_internals


def test_every_relied_on_internal_exists():
    assert rospy_internals.missing_attributes() == []


def test_a_missing_internal_is_found():
    original = list(rospy_internals.REQUIRED)
    try:
        rospy_internals.REQUIRED.append(('rospy.topics', '_PublisherImpl', 'no_such_attribute', 'attr', 'x'))
        rospy_internals.REQUIRED.append(('rospy.topics', '_TopicImpl', 'no_such_field', 'source', 'y'))
        assert rospy_internals.missing_attributes() == [
            ('rospy.topics', '_PublisherImpl', 'no_such_attribute', 'x'),
            ('rospy.topics', '_TopicImpl', 'no_such_field', 'y')]
    finally:
        rospy_internals.REQUIRED[:] = original


def test_missing_internals_name_the_feature():
    class Bare(object):
        pass
    try:
        rospy_internals.connection_sockets(Bare(), 'the stall guard')
    except rospy_internals.InternalsMissing as error:
        assert 'the stall guard is off' in str(error) and error.feature == 'the stall guard'
    else:
        raise AssertionError('no InternalsMissing')
