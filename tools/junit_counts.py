"""Prints 'passed failed' from JUnit XML results.

  junit_counts.py FILE...                  sums the test cases of pytest's (or any) JUnit files
  junit_counts.py --rostest TEST RESULTS   one rostest run: the test cases of each <test> node's own
                                           rosunit-<test-name>.xml, plus one failure for every test node
                                           whose results are missing or that rostest itself marks failed
  junit_counts.py --why FILE...            the failures' texts instead (their last lines), for the suite's
  junit_counts.py --why --rostest TEST RESULTS   last words: a CI log keeps only its tail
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


WHY_LINES = 10   # lines kept of each failure's text: the assertion and the test's own frames


def _own_lines(text):
    """A failure text without the traceback's header and the standard library's frames (unittest's own)."""
    kept, in_stdlib_frame = [], False
    for line in text.strip().splitlines():
        stripped = line.strip()
        if stripped.startswith('Traceback (most recent call last)'):
            continue
        if stripped.startswith('File "'):
            in_stdlib_frame = stripped.startswith('File "/usr/lib/python')
        elif in_stdlib_frame and line.startswith('    '):
            continue
        else:
            in_stdlib_frame = False
        if not in_stdlib_frame:
            kept.append(line)
    return kept


def failure_texts(path):
    """'case: its failure's message and the last lines of its text' for each failed test case of ``path``."""
    texts = []
    for case in ET.parse(path).getroot().iter('testcase'):
        for problem in (case.find('failure'), case.find('error')):
            if problem is None:
                continue
            message = (problem.get('message') or '').strip().splitlines()[:3]
            lines = message + _own_lines(problem.text or '')[-WHY_LINES:]
            texts.append('%s: %s' % (case.get('name'), '\n  '.join(lines) or '(no text)'))
    return texts


def rostest_files(test_file, results_dir):
    """Each <test> node's results file (present or not) of one rostest run."""
    return [os.path.join(results_dir, 'rosunit-%s.xml' % node.get('test-name'))
            for node in ET.parse(test_file).getroot().iter('test')]


def rostest_counts(test_file, results_dir):
    name = os.path.splitext(os.path.basename(test_file))[0]
    summary = os.path.join(results_dir, 'rostest-test_rostest_%s.xml' % name)
    passed = failed = 0
    for results in rostest_files(test_file, results_dir):
        if os.path.exists(results):
            p, f = case_counts(results)
            passed, failed = passed + p, failed + f
        else:
            failed += 1
    if not os.path.exists(summary) or case_counts(summary)[1] and not failed:
        failed += 1
    return passed, failed


def why(args):
    if args[0] == '--rostest':
        files = rostest_files(args[1], args[2])
    else:
        files = args
    for path in files:
        if not os.path.exists(path):
            print('%s: no results (the test node died, or never started: see its log)' % os.path.basename(path))
            continue
        try:
            texts = failure_texts(path)
        except ET.ParseError as error:
            texts = ['%s: unreadable (%s)' % (os.path.basename(path), error)]
        for text in texts:
            print(text)


if __name__ == '__main__':
    if sys.argv[1] == '--why':
        why(sys.argv[2:])
    elif sys.argv[1] == '--rostest':
        print(*rostest_counts(sys.argv[2], sys.argv[3]))
    else:
        print(*([sum(c) for c in zip(*(case_counts(p) for p in sys.argv[1:]))] or (0, 0)))
