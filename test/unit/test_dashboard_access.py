"""Who may use the dashboard (pure): no token on loopback unless one is given; bound wider, a token (given,
or random per start) that only its exact self matches; the address to open, and the line the log gets."""
import pytest

from tutorial_controller.dashboard.access import Access, page_url, token_problem, wider_than_loopback


@pytest.mark.parametrize('address,wide', [('127.0.0.1', False), ('127.0.1.1', False), ('localhost', False),
                                          ('::1', False), ('0.0.0.0', True), ('', True), ('192.168.1.5', True),
                                          ('::', True)])
def test_wider_than_loopback(address, wide):
    assert wider_than_loopback(address) is wide


def test_loopback_needs_no_token():
    access = Access('127.0.0.1')
    assert not access.required and not access.generated and access.token == ''
    assert access.admits() and access.admits(None, None) and access.admits('anything')


@pytest.mark.parametrize('bind', ['0.0.0.0', '', '::', '192.168.1.5'])
def test_wider_than_loopback_makes_a_random_token_each_start(bind):
    first, second = Access(bind), Access(bind)
    assert first.required and first.generated
    assert len(first.token) >= 32 and first.token != second.token
    assert first.admits(first.token) and not first.admits(second.token)


def test_only_the_exact_token_is_admitted():
    access = Access('0.0.0.0', 'a-given-token')
    assert access.required and not access.generated and access.token == 'a-given-token'
    for wrong in (None, '', 'a-given-toke', 'a-given-token ', 'A-GIVEN-TOKEN', 'a-given-token-and-more', '\udcff'):
        assert not access.admits(wrong), repr(wrong)
    assert not access.admits()
    assert access.admits('a-given-token')
    assert access.admits(None, 'a-given-token') and access.admits('wrong', 'a-given-token')   # argument or cookie


def test_a_given_token_is_required_on_loopback_too():
    access = Access('127.0.0.1', 'local-secret')
    assert access.required and not access.admits(None) and access.admits('local-secret')


@pytest.mark.parametrize('token,ok', [('', True), ('12345678', True), ('a' * 64, True), ('1234567', False),
                                      ('with space', False), ('tab\tinside', False)])
def test_token_problem(token, ok):
    assert (token_problem(token) is None) is ok


@pytest.mark.parametrize('bind,url', [('127.0.0.1', 'http://localhost:8080/'), ('127.0.0.2', 'http://127.0.0.2:8080/'),
                                      ('0.0.0.0', 'http://robot-pc:8080/'), ('', 'http://robot-pc:8080/'),
                                      ('::', 'http://robot-pc:8080/'), ('192.168.1.5', 'http://192.168.1.5:8080/'),
                                      ('fe80::1', 'http://[fe80::1]:8080/')])
def test_page_url(bind, url):
    assert page_url(bind, 8080, 'robot-pc') == url


def test_the_url_carries_the_token_when_one_is_needed():
    assert Access('127.0.0.1').url('127.0.0.1', 8080, 'pc') == 'http://localhost:8080/'
    assert Access('127.0.0.1', 'to/ken+&=x').url('127.0.0.1', 8080, 'pc') == \
        'http://localhost:8080/?token=to%2Fken%2B%26%3Dx'
    wide = Access('0.0.0.0')
    assert wide.url('0.0.0.0', 9000, 'pc') == 'http://pc:9000/?token=' + wide.token


def test_the_log_shows_a_generated_token_and_hides_a_given_one():
    wide = Access('0.0.0.0')
    line = wide.announcement('servo', '0.0.0.0', 9000, 'pc')
    assert 'http://pc:9000/?token=' + wide.token in line and 'wider than loopback' in line
    given = Access('0.0.0.0', 'my-own-secret')
    line = given.announcement('air2', '0.0.0.0', 9000, 'pc')
    assert 'my-own-secret' not in line and 'http://pc:9000/?token=<~token>' in line
    assert Access('127.0.0.1').announcement('servo', '127.0.0.1', 8080, 'pc') == 'servo page on http://localhost:8080/'


def test_cookies_are_per_port():
    assert Access.cookie_name(8080) != Access.cookie_name(8081)
