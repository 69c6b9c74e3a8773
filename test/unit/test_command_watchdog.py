"""The robot-side command watchdog (tutorial_controller.sim.watchdog): counted in steps, fires once per
silence, re-arms with the next command, nothing before the first command, 0 disables it."""
import pytest

from tutorial_controller.sim.watchdog import CommandWatchdog, timeout_steps


def test_timeout_in_whole_steps():
    assert timeout_steps(0.1, 1e-3) == 100
    assert timeout_steps(0.0004, 1e-3) == 1      # > 0 never rounds to "off"
    assert timeout_steps(0.0, 1e-3) == 0


def test_fires_once_after_the_timeout_and_rearms():
    dog = CommandWatchdog(10)
    assert not any(dog.expired(k) for k in range(0, 50))     # no command yet: nothing to expire
    dog.commanded(50)
    assert [k for k in range(51, 100) if dog.expired(k)] == [61]
    assert dog.stopped and dog.stops == 1
    dog.commanded(100)
    assert not dog.stopped
    assert [k for k in range(101, 200) if dog.expired(k)] == [111]
    assert dog.stops == 2


def test_commands_in_time_keep_it_quiet_and_the_longest_gap_is_kept():
    dog = CommandWatchdog(10)
    for k in (0, 10, 17, 27):
        dog.commanded(k)
        assert not any(dog.expired(j) for j in range(k + 1, k + 11))
    assert dog.stops == 0
    assert dog.longest_gap_steps == 10
    assert dog.expired(38)
    dog.commanded(1000)                     # after a stop: not a gap of the commanding
    assert dog.longest_gap_steps == 10


def test_zero_never_fires():
    dog = CommandWatchdog(0)
    dog.commanded(0)
    assert not any(dog.expired(k) for k in range(1, 10000))


def test_negative_is_refused():
    with pytest.raises(ValueError):
        CommandWatchdog(-1)


def test_the_stop_is_read_off_the_encoder():
    from tutorial_controller.lab.stop_trace import stop_after_last_command
    commanded = [(0.01 * k, 0.02 * k, 2.0 - 0.02 * k) for k in range(10)]        # the PID's speed falls
    held = [(0.01 * k, 0.02 * k, 1.75) for k in range(10, 30)]                     # the last command, held
    braking = [(0.30, 0.6, 0.4)]
    rest = [(0.01 * k, 0.61, 0.0) for k in range(31, 60)]
    assert stop_after_last_command(commanded + held + braking + rest) == (0.10, 1.75, 0.31, 0.61)
    assert stop_after_last_command(commanded + held + rest)[:3] == (0.10, 1.75, 0.31)
    assert stop_after_last_command(commanded + held) is None                       # not at rest
    assert stop_after_last_command(rest) is None                                   # never moved
