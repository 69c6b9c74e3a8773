"""tools/junit_counts.py: the suite's counts, and the failures' texts it ends with (a CI log keeps only
its tail, so the reason has to be there)."""
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TOOL = os.path.join(ROOT, 'tools', 'junit_counts.py')

RESULTS = '''<testsuite>
<testcase classname="a" name="test_passes"/>
<testcase classname="a" name="test_fails"><failure message="m" type="AssertionError">Traceback (most recent call last):
  File "x.py", line 3, in test_fails
AssertionError: 0.129 not less than 0.085 : step to 2.00</failure></testcase>
<testcase classname="a" name="test_skipped"><skipped/></testcase>
</testsuite>'''

ROSTEST = '''<launch>
  <test test-name="heard" pkg="p" type="heard.py"/>
  <test test-name="never_ran" pkg="p" type="never_ran.py"/>
</launch>'''


def run(*args):
    return subprocess.run([sys.executable, TOOL] + list(args), check=True, capture_output=True,
                          text=True).stdout


def test_counts_and_the_failure_text(tmp_path):
    results = tmp_path / 'r.xml'
    results.write_text(RESULTS)
    assert run(str(results)).split() == ['1', '1']
    why = run('--why', str(results))
    assert why.startswith('test_fails: ')
    assert 'AssertionError: 0.129 not less than 0.085 : step to 2.00' in why
    assert 'test_passes' not in why and 'test_skipped' not in why


def test_rostest_missing_results_are_failures_and_said_so(tmp_path):
    test_file = tmp_path / 'scenario.test'
    test_file.write_text(ROSTEST)
    (tmp_path / 'rosunit-heard.xml').write_text(RESULTS)
    (tmp_path / 'rostest-test_rostest_scenario.xml').write_text('<testsuite><testcase name="x"/></testsuite>')
    assert run('--rostest', str(test_file), str(tmp_path)).split() == ['1', '2']
    why = run('--why', '--rostest', str(test_file), str(tmp_path))
    assert 'test_fails: ' in why
    assert 'rosunit-never_ran.xml: no results' in why
