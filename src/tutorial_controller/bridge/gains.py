"""The PID's gains as Foxglove parameters (pure): ``kp``, ``ki`` and ``kd``, a value a client sets judged by
the server's own specs (``servo.pid_params.PID_PARAMS``) before it goes to the server."""
from tutorial_controller.dashboard.validation import InputError
from tutorial_controller.params import ParamError
from tutorial_controller.servo.pid_params import GAINS, PID_PARAMS

SPECS = {spec.name: spec for spec in PID_PARAMS if spec.name in GAINS}


def checked_gain(name, value):
    """The gain's value as the server takes it; InputError with the spec's reason otherwise."""
    if name not in SPECS:
        raise InputError('unknown parameter %r (the bridge has %s)' % (name, ', '.join(GAINS)))
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError('%s: %r is not a number' % (name, value))
    try:
        return SPECS[name].convert(float(value))
    except ParamError as error:
        raise InputError(str(error))
