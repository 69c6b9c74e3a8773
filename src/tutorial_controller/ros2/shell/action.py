"""``tutorial_ros2 action send_goal|cancel``: a goal to ``pid_control``, ``fuzzy_control`` or ``air2_control``
with its feedback (``--feedback``) and end state printed, as ``ros2 action send_goal`` does (Ctrl-C cancels
it and waits for its end); every goal of an action cancelled (the action's ``cancel_goal`` service with no
goal id: ``ros2 service call ACTION/_action/cancel_goal action_msgs/srv/CancelGoal``). The goal is sent once
more when unanswered (``ros2.goal_client.send_goal``: a request written before discovery matched is lost).
"""
import threading
import time
import uuid

from action_msgs.msg import GoalStatus
from action_msgs.srv import CancelGoal
from rclpy.action import ActionClient

from tutorial_controller.ros2.goal_client import cancel_async, result_async, send_goal as send_once_more, state_names
from tutorial_controller.ros2.shell.fields import from_text, interface_class, to_text


SERVER_WAIT_S = 10.0   # wall s for the action server to be discovered
CANCEL_RESULTS = {CancelGoal.Response.ERROR_NONE: 'accepted', CancelGoal.Response.ERROR_REJECTED: 'rejected',
                  CancelGoal.Response.ERROR_UNKNOWN_GOAL_ID: 'unknown goal',
                  CancelGoal.Response.ERROR_GOAL_TERMINATED: 'goal already ended'}


def send_goal(node, args, stop):
    action_type = interface_class(args.type, 'action')
    goal = from_text(action_type.Goal, args.values)
    client = ActionClient(node, action_type, args.action)
    print('Waiting for an action server to become available...', flush=True)
    if not client.wait_for_server(timeout_sec=SERVER_WAIT_S):
        print('no action server %s within %g s' % (args.action, SERVER_WAIT_S))
        return 1
    print('Sending goal:\n  %s\n' % to_text(goal).replace('\n', '\n  '), flush=True)

    def feedback(message):
        print('Feedback:\n  %s\n' % to_text(message.feedback).replace('\n', '\n  '), flush=True)
    handle = send_once_more(client, goal, node.executor, feedback if args.feedback else None)
    if handle is None:
        print('the server did not answer the goal')
        return 1
    if not handle.accepted:
        print('Goal was rejected.')
        return 1
    print('Goal accepted with ID: %s\n' % uuid.UUID(bytes=bytes(handle.goal_id.uuid)).hex, flush=True)
    ended = threading.Event()
    result = result_async(node.executor, handle)
    result.add_done_callback(lambda _: ended.set())
    cancelled = False
    while not ended.wait(0.1):
        if stop.is_set() and not cancelled:
            cancelled = True
            print('Canceling goal...', flush=True)
            cancel_async(node.executor, handle)
    answer = result.result()
    print('Result:\n  %s\n' % to_text(answer.result).replace('\n', '\n  '))
    state = state_names().get(answer.status, str(answer.status))
    print('Goal finished with status: %s' % state, flush=True)
    return 0 if answer.status in (GoalStatus.STATUS_SUCCEEDED, GoalStatus.STATUS_CANCELED) or cancelled else 1


def cancel(node, args, stop):
    service = node.create_client(CancelGoal, '%s/_action/cancel_goal' % args.action.rstrip('/'))
    if not service.wait_for_service(timeout_sec=SERVER_WAIT_S):
        print('no action server %s within %g s' % (args.action, SERVER_WAIT_S))
        return 1
    request = CancelGoal.Request()   # no goal id and no stamp: every goal of the action
    answered = threading.Event()
    future = service.call_async(request)
    future.add_done_callback(lambda _: answered.set())
    deadline = time.monotonic() + SERVER_WAIT_S
    while not answered.wait(0.1):
        if stop.is_set() or time.monotonic() > deadline:
            print('no answer from %s' % args.action)
            return 1
    response = future.result()
    goals = [uuid.UUID(bytes=bytes(info.goal_id.uuid)).hex for info in response.goals_canceling]
    print('cancel %s: %s; goals canceling: %s' % (args.action, CANCEL_RESULTS.get(response.return_code,
                                                  response.return_code), ', '.join(goals) or 'none'))
    return 0 if response.return_code in (CancelGoal.Response.ERROR_NONE,
                                         CancelGoal.Response.ERROR_GOAL_TERMINATED) or not goals else 1


def add_commands(commands):
    action = commands.add_parser('action', help='send or cancel goals (ros2 action)').add_subparsers(
        dest='verb', required=True)
    s = action.add_parser('send_goal', help='send a goal, print its end state (Ctrl-C cancels it)')
    s.add_argument('action', help='e.g. /pid_control')
    s.add_argument('type', help='e.g. tutorial_controller_interfaces/action/Tutorial')
    s.add_argument('values', nargs='?', default='{}', help='the goal\'s fields as YAML, e.g. "{position: 1.0}"')
    s.add_argument('-f', '--feedback', action='store_true', help='print the feedback')
    s.set_defaults(run=send_goal)
    c = action.add_parser('cancel', help='cancel every goal of an action')
    c.add_argument('action')
    c.set_defaults(run=cancel)
