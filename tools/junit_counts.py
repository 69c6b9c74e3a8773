"""Prints 'passed failed' from JUnit XML results.

  junit_counts.py FILE...                  sums the test cases of pytest's (or any) JUnit files
  junit_counts.py --rostest TEST RESULTS   one rostest run: the test cases of each <test> node's own
                                           rosunit-<test-name>.xml, plus one failure for every test node
                                           whose results are missing or that rostest itself marks failed
"""
import os
import sys
import xml.etree.ElementTree as ET


def case_counts(path):
    passed = failed = 0
    root = ET.parse(path).getroot()
    for case in root.iter('testcase'):
        if case.find('failure') is not None or case.find('error') is not None:
            failed += 1
        elif case.find('skipped') is None:
            passed += 1
    return passed, failed


def rostest_counts(test_file, results_dir):
    name = os.path.splitext(os.path.basename(test_file))[0]
    summary = os.path.join(results_dir, 'rostest-test_rostest_%s.xml' % name)
    passed = failed = 0
    for node in ET.parse(test_file).getroot().iter('test'):
        results = os.path.join(results_dir, 'rosunit-%s.xml' % node.get('test-name'))
        if os.path.exists(results):
            p, f = case_counts(results)
            passed, failed = passed + p, failed + f
        else:
            failed += 1
    if not os.path.exists(summary) or case_counts(summary)[1] and not failed:
        failed += 1
    return passed, failed


if __name__ == '__main__':
    if sys.argv[1] == '--rostest':
        totals = rostest_counts(sys.argv[2], sys.argv[3])
    else:
        totals = [sum(c) for c in zip(*(case_counts(p) for p in sys.argv[1:]))] or (0, 0)
    print(*totals)
