#!/usr/bin/env python3
"""The house rules of docs/architecture.md: no hand-written source file over 600 lines and no
function over 120 lines, and no Catch2 test name that ctest's discovery would split or take for an
option (one holding ';' or starting with '-'). Prints each offender; exits 1 if there is one.

A function is a brace block opened at the end of a line that looks like a definition's head (not a
control statement, class, namespace, lambda or initializer), counted from its head line to its
closing brace. Usage: scripts/check_sizes.py [ROOT]"""
import os
import re
import subprocess
import sys

MAX_FILE, MAX_FUNCTION = 600, 120
SOURCES = ('.h', '.cpp', '.cu', '.cuh')
TEST_NAME = re.compile(r'^\s*TEST_CASE\(\s*"((?:\\.|[^"\\])*)"')
HEAD = re.compile(r'^\s*[\w:<>,~*&\[\]\s]*[\w>\]]\s*\([^;]*\)\s*(const)?\s*(noexcept)?\s*(override)?\s*(->\s*[\w:<>]+)?\s*\{\s*$')
NOT_FUNCTION = re.compile(r'^\s*(if|for|while|switch|catch|else|do|namespace|class|struct|enum|union|return)\b|=\s*\[|\]\s*\(|^\s*\[')


def strip(line):
    line = re.sub(r'"(\\.|[^"\\])*"', '""', line)
    line = re.sub(r"'(\\.|[^'\\])*'", "''", line)
    return line.split('//')[0]


def functions(lines):
    out = []
    stack = []  # (is_function, head_line)
    for n, raw in enumerate(lines):
        line = strip(raw)
        for k, ch in enumerate(line):
            if ch == '{':
                head = line[:k + 1]
                is_fn = (k == len(line.rstrip()) - 1 and HEAD.match(head) is not None and not NOT_FUNCTION.search(head)
                         and not any(f for f, _ in stack))
                stack.append((is_fn, n))
            elif ch == '}' and stack:
                is_fn, start = stack.pop()
                if is_fn:
                    out.append((start + 1, n - start + 1, lines[start].strip()))
    return out


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), '..')
    files = subprocess.check_output(['git', '-C', root, 'ls-files', '-co', '--exclude-standard'], text=True).split()
    bad = 0
    for f in sorted(files):
        if not f.endswith(SOURCES) or f.startswith('build/'):
            continue
        path = os.path.join(root, f)
        if not os.path.isfile(path):
            continue
        lines = open(path, encoding='utf-8', errors='replace').read().split('\n')
        if len(lines) - 1 > MAX_FILE:
            print(f'{f}: {len(lines) - 1} lines (at most {MAX_FILE})')
            bad += 1
        for n, line in enumerate(lines):
            m = TEST_NAME.match(line)
            if m and (';' in m.group(1) or m.group(1).startswith('-')):
                print(f'{f}:{n + 1}: test name with ";" or a leading "-" (ctest splits or misreads it): {m.group(1)[:80]}')
                bad += 1
        for start, length, head in functions(lines):
            if length > MAX_FUNCTION:
                print(f'{f}:{start}: function of {length} lines (at most {MAX_FUNCTION}): {head[:80]}')
                bad += 1
    print(f'check_sizes: {bad} over the limits' if bad else 'check_sizes: every file and function within the limits')
    return 1 if bad else 0


if __name__ == '__main__':
    sys.exit(main())
