"""Who may use the dashboard (pure, no rospy).

On loopback only this machine reaches the port, so no token is needed unless ``~token`` is set. Bound
wider, the dashboard requires a token: ``~token``, or a random one made at each start and printed once
to the log in the address to open (``http://host:port/?token=...``). The page, its static files and its
WebSocket are refused without it; the page's requests travel only on an admitted WebSocket. A token
comes as the ``token`` query argument or as the cookie the admitted page sets (so that the page's
scripts and styles load), and is compared in constant time.
"""
import hmac
import secrets
from urllib.parse import quote, urlsplit

TOKEN_BYTES = 24     # random bytes of a generated token (32 URL-safe characters)
TOKEN_MIN_CHARS = 8  # a given ~token shorter than this is refused: it would be guessed
EVERY_INTERFACE = ('', '0.0.0.0', '::')


def wider_than_loopback(address):
    """Whether a listening address reaches beyond this machine ('' and 0.0.0.0: every interface)."""
    return not (address in ('localhost', '::1') or address.startswith('127.'))


def token_problem(token):
    """Why a given ``~token`` cannot be used, or None ('' means: none given)."""
    if token == '':
        return None
    if len(token) < TOKEN_MIN_CHARS or any(c.isspace() for c in token):
        return "must be '' or at least %d characters without spaces" % TOKEN_MIN_CHARS
    return None


class Access(object):
    """The token rule of one start of the dashboard on ``bind``: ``required``, ``token`` (the given
    one, or one generated here: ``generated``), ``admits(...)``."""

    def __init__(self, bind, token=''):
        self.required = bool(token) or wider_than_loopback(bind)
        self.generated = self.required and not token
        self.token = secrets.token_urlsafe(TOKEN_BYTES) if self.generated else token
        self._expected = self.token.encode('utf-8')

    def admits(self, *presented):
        """Whether any of the tokens presented (None: none came that way) is the right one."""
        if not self.required:
            return True
        right = False
        for token in presented:
            if token is not None:
                right |= hmac.compare_digest(token.encode('utf-8', 'replace'), self._expected)
        return right

    @staticmethod
    def cookie_name(port):
        # per port: browsers keep one cookie jar per host, whatever the port
        return 'dashboard_token_%d' % port

    def url(self, bind, port, hostname):
        """The address to open (with the token when one is needed)."""
        return page_url(bind, port, hostname, self.token if self.required else None)

    def announcement(self, page, bind, port, hostname):
        """The log line saying where the page is: a generated token in full (the log is the only place
        it is told), a given ``~token`` as a placeholder."""
        if not self.required:
            return '%s page on %s' % (page, page_url(bind, port, hostname))
        if self.generated:
            return ('%s page on %s (listening on %s, wider than loopback: the page needs this token, new at '
                    'each start)' % (page, self.url(bind, port, hostname), bind or "''"))
        return '%s page on %s?token=<~token> (the page needs the token given in ~token)' % (
            page, page_url(bind, port, hostname))


def page_url(bind, port, hostname, token=None):
    """``http://host:port/`` for a dashboard listening on ``bind``: localhost for 127.0.0.1, this
    machine's ``hostname`` for every interface, else the address itself."""
    if bind == '127.0.0.1':
        host = 'localhost'
    elif bind in EVERY_INTERFACE:
        host = hostname
    else:
        host = '[%s]' % bind if ':' in bind else bind
    url = 'http://%s:%d/' % (host, port)
    return url + '?token=' + quote(token, safe='') if token else url


def same_origin(origin, host):
    """Whether a WebSocket's ``Origin`` header names the ``Host`` it was sent to (scheme aside), as a page
    this dashboard served sends it; a page of another site sends its own. A client with no Origin (not a
    browser: tornado asks only when one came) is judged by the token alone."""
    if not host:
        return False
    netloc = urlsplit(origin).netloc.lower()
    return bool(netloc) and netloc == host.lower()
