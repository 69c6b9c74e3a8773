"""The Foxglove bridge's parameters and where it may listen (pure). The Foxglove WebSocket protocol has no
authentication: a bridge bound wider than loopback lets anyone who reaches the port see the topics and
publish the commands, so it starts so only when told ``~allow_remote``."""
from tutorial_controller.dashboard.access import wider_than_loopback
from tutorial_controller.params import Param, ParamError, one_of

DEFAULT_PORT = 8765


def _port(value):
    return None if 0 <= value <= 65535 else 'must be a TCP port in [0, 65535]'


PARAMS = [
    Param('controller', 'pid', str, one_of('pid', 'fuzzy', 'air2'), "'pid', 'fuzzy' or 'air2' (in the robot's namespace)"),
    Param('server', '', str, None, "the controller's node (its limits and gains); '' = its usual name"),
    Param('port', DEFAULT_PORT, int, _port, 'TCP port of the Foxglove WebSocket server; 0 = any free one'),
    Param('bind', '127.0.0.1', str, lambda v: None if v.strip() else 'must not be empty', 'address to listen on'),
    Param('allow_remote', False, bool, None, 'listen wider than loopback (the protocol has no authentication)'),
]
USUAL_SERVERS = {'pid': 'TutorialServer', 'fuzzy': 'FuzzyServer', 'air2': 'air2_server'}


def check_bind(settings):
    """ParamError when ``~bind`` reaches beyond this machine without ``~allow_remote``."""
    if wider_than_loopback(settings['bind']) and not settings['allow_remote']:
        raise ParamError("~bind = %r reaches beyond this machine and the Foxglove WebSocket protocol has no "
                         "authentication: set ~allow_remote true (allow_remote:=true) to listen there anyway"
                         % settings['bind'])
