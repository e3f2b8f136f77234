"""The addresses the panel is served at, and which requests come from its own page (pure but for the lookup
of the machine's own addresses).

A web page of another origin open in any browser on the panel PC can reach the panel's port; so
can a DNS-rebinding page, whose name resolves to the panel's address. Every HTTP request and
WebSocket is therefore checked (:func:`request_refusal`):

- ``Host`` names one of the served addresses (with the served port): a rebound name is refused;
- ``Origin``, when the browser sends it (every WebSocket, every non-GET request), is the panel's own:
  ``<scheme>://<served address>:<port>``; a page served from another port of the same host is refused
  (a cookie does not tell ports apart, an origin does);
- ``Sec-Fetch-Site``, when sent, is ``same-origin`` or ``none`` (an address typed or opened by the
  kiosk): an image, a form or a link of another page (``same-site``, ``cross-site``) is refused.

Served addresses: the loopback names and addresses; for a wildcard bind (``0.0.0.0``, ``::``) also the
machine's host names and any IP literal that is one of its own addresses; for another bind address,
that address; plus ``server_names`` from config/hmi.yaml (a DNS name the cell network uses).
"""
import ipaddress
import socket
from functools import lru_cache
from urllib.parse import urlsplit

__all__ = ['ServedAddresses', 'request_refusal']

_LOOPBACK_NAMES = ('localhost', '127.0.0.1', '::1')
_SAFE_FETCH_SITES = ('same-origin', 'none')


def _ip(text):
    try:
        return ipaddress.ip_address(text)
    except ValueError:
        return None


@lru_cache(maxsize=64)
def _is_own_address(text):
    """True when ``text`` is an IP address of this machine (a socket can be bound to it)."""
    address = _ip(text)
    if address is None:
        return False
    family = socket.AF_INET6 if address.version == 6 else socket.AF_INET
    try:
        with socket.socket(family, socket.SOCK_DGRAM) as probe:
            probe.bind((str(address), 0))
        return True
    except OSError:
        return False


class ServedAddresses:
    """Where the panel is served: scheme, port and the host names and addresses a request may name.

    Parameters
    ----------
    bind_host : str
        The address the server listens on.
    port : int
    tls : bool
        https / wss when True.
    server_names : iterable of str
        More names the panel is reached by (config/hmi.yaml ``server_names``).
    """

    def __init__(self, bind_host, port, tls=False, server_names=()):
        self.port, self.scheme = int(port), 'https' if tls else 'http'
        self.wildcard = bind_host in ('0.0.0.0', '::', '')
        names = set(_LOOPBACK_NAMES) | {n.strip().lower() for n in server_names if n.strip()}
        if self.wildcard:
            hostname = socket.gethostname().lower()
            names |= {hostname, f'{hostname}.local', socket.getfqdn().lower()}
        else:
            names.add(bind_host.lower())
        self.names = frozenset(names)

    def host_allowed(self, host):
        """True when ``host`` (a name or address, no port) is one of the served addresses."""
        host = host.lower().strip('[]')
        if host in self.names:
            return True
        return self.wildcard and _is_own_address(host)

    def authority_allowed(self, authority):
        """True for a ``Host`` header (``name[:port]``) naming a served address and the served port."""
        try:
            parts = urlsplit(f'//{authority}')
            host, port = parts.hostname, parts.port
        except ValueError:
            return False
        if host is None:
            return False
        default = 443 if self.scheme == 'https' else 80
        return (port or default) == self.port and self.host_allowed(host)

    def origin_allowed(self, origin):
        """True for an ``Origin`` header that is the panel's own page."""
        try:
            parts = urlsplit(origin)
            host, port = parts.hostname, parts.port
        except ValueError:
            return False
        if parts.scheme != self.scheme or host is None or parts.path not in ('', '/'):
            return False
        default = 443 if self.scheme == 'https' else 80
        return (port or default) == self.port and self.host_allowed(host)

    def url(self, host):
        """The panel's address for people, ``<scheme>://<host>:<port>/``."""
        shown = f'[{host}]' if ':' in host else host
        return f'{self.scheme}://{shown}:{self.port}/'


def request_refusal(served, headers):
    """Why a request must be refused (str), or None; ``headers``: lower-case names to values."""
    host = headers.get('host', '')
    if not served.authority_allowed(host):
        return f'Host {host!r} is not an address of this panel'
    origin = headers.get('origin')
    if origin is not None and not served.origin_allowed(origin):
        return f'Origin {origin!r} is not this panel\'s page'
    site = headers.get('sec-fetch-site')
    if site is not None and site not in _SAFE_FETCH_SITES:
        return f'a request from another page ({site}) is refused'
    return None
