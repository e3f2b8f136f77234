"""The served addresses and the request check (acme_hmi.origins), without a server."""
import socket

import pytest

from acme_hmi.origins import ServedAddresses, request_refusal


def test_a_loopback_panel_answers_its_loopback_names_on_its_port_only():
    served = ServedAddresses('127.0.0.1', 8080)
    for host in ('127.0.0.1:8080', 'localhost:8080', '[::1]:8080', 'LOCALHOST:8080'):
        assert served.authority_allowed(host), host
    for host in ('127.0.0.1:8081', '127.0.0.1', 'rebound.example.com:8080', socket.gethostname() + ':8080', '',
                 '[::1', 'a:b:c'):
        assert not served.authority_allowed(host), host
    assert served.origin_allowed('http://localhost:8080') and not served.origin_allowed('https://localhost:8080')
    assert not served.origin_allowed('http://127.0.0.1:8080/evil') and not served.origin_allowed('null')


def test_a_wildcard_panel_answers_the_machines_names_and_addresses_and_server_names():
    served = ServedAddresses('0.0.0.0', 443, tls=True, server_names=['acme-pi.cell.lan', ' '])
    assert served.authority_allowed(f'{socket.gethostname()}')             # 443 is https's own port
    assert served.authority_allowed('acme-pi.cell.lan:443') and served.authority_allowed('127.0.0.2')
    assert not served.authority_allowed('203.0.113.7')                    # not one of this machine's addresses
    assert served.origin_allowed('https://acme-pi.cell.lan') and not served.origin_allowed('http://acme-pi.cell.lan')
    assert served.url('acme-pi') == 'https://acme-pi:443/'


@pytest.mark.parametrize('headers, refused', [
    ({'host': '127.0.0.1:8080'}, None),
    ({'host': '127.0.0.1:8080', 'origin': 'http://127.0.0.1:8080', 'sec-fetch-site': 'same-origin'}, None),
    ({'host': '127.0.0.1:8080', 'sec-fetch-site': 'none'}, None),
    ({}, "Host '' is not an address"),
    ({'host': '127.0.0.1:8080', 'origin': 'http://127.0.0.1:8000'}, "Origin 'http://127.0.0.1:8000'"),
    ({'host': '127.0.0.1:8080', 'sec-fetch-site': 'same-site'}, 'another page (same-site)')])
def test_request_refusal_names_what_is_wrong(headers, refused):
    answer = request_refusal(ServedAddresses('127.0.0.1', 8080), headers)
    assert answer is None if refused is None else refused in answer
