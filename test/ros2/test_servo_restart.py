"""A servo simulator restart under the PID server on rclpy, as ROS 1's pid_time_jump: the simulator killed and
started again, its /clock from 0, ROS time jumps back; the running goal ends ABORTED with the time-jump
reason and the servo is left safe; the server takes the next goal, which starts afresh: the PID's integral
from zero, so the first step's command is kp * error exactly (a first step neither integrates nor
differentiates; an integral carried over from the old world would add ki * its value). Judged on the
server's own messages: its log line, its commands and its per-step errors, paired by their send times."""
import time

from servo_rig import SIM, ServoRig
from tutorial_controller.pid import CHAPTER_GAINS
from tutorial_controller.ros2.goal_client import result_async

KP = CHAPTER_GAINS['kp']
SIM_PARAMS = [('use_sim_time', 'true'), ('real_time_factor', 1.0), ('command_mode', 'velocity')]


def test_a_simulator_restart_aborts_the_goal_and_the_next_one_starts_afresh(nodes, probe):
    # the restart is under test, not liveness: a new simulator process can take longer than the 2 s default
    # to send its first /clock on a busy machine
    rig = ServoRig(nodes, probe, server=[('liveness_timeout', 30.0)])
    first = rig.send(1.0)
    assert first.accepted
    probe.wait_for(lambda: rig.sim_now() > 3.0 and rig.settled_near(1.0, 0.5), 30, '3 s of the first goal')
    before = rig.sim_now()
    rig.sim.kill()
    rig.sim = nodes(SIM, SIM_PARAMS)
    probe.wait_for(lambda: rig.sim_now() < before, 30, "the new simulator's readings, ROS time from 0")
    assert rig.result(first, timeout=30) == ('ABORTED', False)
    probe.wait_for(lambda: 'ROS time jumped back to' in rig.server.output(), 5, "the server's time-jump line")
    assert 'goal 1 aborted: ROS time jumped back to' in rig.server.output()
    probe.wait_for(lambda: rig.heard(rig.commands)[-1][2].data == 0.0, 5, 'the safe command last')

    # the next goal; one sent before the new simulator's first reading reaches the server is rightly
    # ABORTED ("no reading"): sent again until the server steps it
    deadline = time.monotonic() + 30
    while True:
        seen = probe.written('/control/error')
        second = rig.send(-0.5)
        assert second.accepted
        ended = result_async(probe.node.executor, second)
        probe.wait_for(lambda: ended.done() or probe.written('/control/error') > seen, 10, "the goal's first step")
        if not ended.done():
            break
        assert time.monotonic() < deadline, 'the server had no reading of the new simulator for 30 s'
        time.sleep(0.2)
    probe.wait_for(lambda: any(m.x == -0.5 for _, _, m in rig.heard(rig.errors)), 10, 'the first step of -0.5')
    errors = rig.heard(rig.errors)
    step_sent, _, step = next(e for e in errors if e[2].x == -0.5)
    # the step's command went out before its error and after the step before (``_send``: the command, then
    # the error; a loaded machine may deschedule the control thread between the two)
    before = max((e[0] for e in errors if e[0] < step_sent), default=0)
    commands = [c for c in rig.heard(rig.commands) if before < c[0] <= step_sent]
    assert commands, "the first step's command not heard"
    command_sent, _, command = max(commands, key=lambda c: c[0])
    print('first step of the goal after the restart: error %.6f, command %.6f (kp * error %.6f), %.3f ms apart'
          % (step.z, command.data, KP * step.z, (step_sent - command_sent) / 1e6))
    assert abs(command.data - KP * step.z) < 1e-9, 'the integral carried over the restart'
    probe.wait_for(lambda: rig.settled_near(-0.5, 0.05), 40, 'the goal after the restart converging')
    assert second.status == 2   # EXECUTING
    rig.cancel(second)
    assert rig.result(second) == ('CANCELED', False)
