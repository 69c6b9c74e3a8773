"""How lab.side_by_side reads its launch specs (NAME=[CHECKOUT][:ARG:=VALUE ...])."""
import os

from tutorial_controller.lab.side_by_side import parse


def test_a_spec_names_a_checkout_and_launch_arguments():
    assert parse('old=/tmp/old:clock_rate:=200 rate:=50') == ('old', '/tmp/old', {'clock_rate': '200', 'rate': '50'})


def test_this_checkout_and_no_arguments_by_default():
    assert parse('now=') == ('now', None, {})
    assert parse('fast=:clock_rate:=200') == ('fast', None, {'clock_rate': '200'})


def test_a_relative_checkout_is_made_absolute():
    assert parse('old=wt/old')[1] == os.path.abspath('wt/old')
