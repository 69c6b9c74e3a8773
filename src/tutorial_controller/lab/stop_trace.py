"""How a servo stopped after its last command, read off its encoder trace (the watchdog's tests and the
multi-machine check judge the simulator's command watchdog by it)."""
def stop_after_last_command(readings, same=1e-4, at_rest=1e-3):
    """How a velocity-mode servo stopped, read off its encoder: ``readings`` are (stamp, position, velocity),
    ending at rest. While a controller commands, the speed changes from one reading to the next; once the
    commands stop, the last one holds the speed exactly (a plateau, within ``same``) until the watchdog
    stops the servo. Returns (stamp of the plateau's first reading, its speed, stamp of the first reading
    of the final rest, the position there), or None when the readings do not end at rest after moving.
    The last command reached the servo within one reading period before the plateau's first reading."""
    rest = len(readings)
    while rest > 0 and abs(readings[rest - 1][2]) < at_rest:
        rest -= 1
    if rest == len(readings) or rest < 2:
        return None
    end = rest - 1
    if abs(readings[end][2] - readings[end - 1][2]) > same:     # one reading caught mid-deceleration
        end -= 1
    start = end
    while start > 0 and abs(readings[start - 1][2] - readings[end][2]) <= same:
        start -= 1
    return readings[start][0], readings[end][2], readings[rest][0], readings[rest][1]
