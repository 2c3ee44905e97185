#!/usr/bin/env python3
"""Mutation check: does the test suite reject small, deliberate bugs?

Each mutant of the list (default tests/mutants.tsv) replaces one exact piece of source text. The
check copies the working tree (or a commit, --ref) into a scratch folder; the tree itself is never
modified, so an interrupted check leaves nothing behind, and only changed files are rewritten, so a
later check rebuilds only what changed. It builds the copy, runs the tests each mutant names on the
unmutated build (they must pass, or nothing could be "killed"), then for every mutant applies it,
rebuilds incrementally, runs those tests and restores the file.

  KILLED           a named test failed (or timed out)
  SURVIVED         every named test passed: the suite cannot tell this bug from the program
  NOT APPLICABLE   the text is not found exactly once, the file is missing, no test matches the
                   regex, or the mutant does not compile (a stale list entry, not a kill)

Exit 0 only when every mutant is killed; 1 when one survived or is not applicable; 2 on a usage
error or a failing baseline.

List format, one mutant per line, tab-separated, '#' starts a comment line:
  name <TAB> file <TAB> exact text <TAB> replacement <TAB> tests
tests is a ctest regex of the tests that should kill the mutant, optionally preceded by the build
targets that hold them in brackets ("[core_tests] ^sppm\."): only those are rebuilt, which makes
a mutant of a core file cost one object and one link instead of every binary.
In the text and replacement, '\\t' and '\\n' stand for a tab and a newline, '\\\\' for a backslash.

Set MUTATION_BUILD_LOCK=FILE to take flock(1) on FILE around every build, so the check can share
a machine with other builds without running two at once.
"""
import argparse
import filecmp
import os
import shutil
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


class Mutant:
    def __init__(self, line_no, fields):
        self.line_no = line_no
        self.name, self.file, text, repl, tests = fields
        self.text = unescape(text)
        self.replacement = unescape(repl)
        self.targets = []
        tests = tests.strip()
        if tests.startswith('['):
            close = tests.index(']')
            self.targets = tests[1:close].split()
            tests = tests[close + 1:].strip()
        self.tests = tests


def unescape(s):
    out, i = [], 0
    while i < len(s):
        if s[i] == '\\' and i + 1 < len(s) and s[i + 1] in 'tn\\':
            out.append({'t': '\t', 'n': '\n', '\\': '\\'}[s[i + 1]])
            i += 2
        else:
            out.append(s[i])
            i += 1
    return ''.join(out)


def read_list(path):
    mutants, names = [], set()
    with open(path, encoding='utf-8') as f:
        for n, raw in enumerate(f, 1):
            line = raw.rstrip('\n')
            if not line.strip() or line.lstrip().startswith('#'):
                continue
            fields = line.split('\t')
            if len(fields) != 5 or not all(fields[i] for i in (0, 1, 2, 4)):
                sys.exit(f'{path}:{n}: expected 5 tab-separated fields '
                         f'(name, file, text, replacement, tests), got {len(fields)}')
            m = Mutant(n, fields)
            if m.name in names:
                sys.exit(f'{path}:{n}: duplicate mutant name "{m.name}"')
            names.add(m.name)
            mutants.append(m)
    if not mutants:
        sys.exit(f'{path}: no mutants')
    return mutants


def build_cmd(build, jobs, targets=()):
    cmd = ['cmake', '--build', build, '-j', jobs]
    if targets:
        cmd += ['--target'] + list(targets)
    lock = os.environ.get('MUTATION_BUILD_LOCK')
    return ['flock', lock] + cmd if lock else cmd


def run(cmd, cwd, log, timeout=None):
    with open(log, 'ab') as out:
        try:
            return subprocess.run(cmd, cwd=cwd, stdout=out, stderr=subprocess.STDOUT,
                                  timeout=timeout).returncode
        except subprocess.TimeoutExpired:
            return 'timeout'


def sync_tree(src, dst, skip_top=()):
    """Makes dst a copy of src, rewriting only files whose bytes differ (so an incremental build
    of the scratch tree recompiles only what changed since the last check)."""
    os.makedirs(dst, exist_ok=True)
    keep = set()
    for folder, dirs, files in os.walk(src):
        rel = os.path.relpath(folder, src)
        if rel == '.':
            dirs[:] = [d for d in dirs if d not in skip_top and not d.startswith('build') and d != '.git']
        out = os.path.join(dst, rel)
        os.makedirs(out, exist_ok=True)
        keep.add(os.path.normpath(out))
        for f in files:
            a, b = os.path.join(folder, f), os.path.join(out, f)
            keep.add(os.path.normpath(b))
            if os.path.islink(a):
                if os.path.lexists(b):
                    os.remove(b)
                os.symlink(os.readlink(a), b)
            elif not (os.path.isfile(b) and filecmp.cmp(a, b, shallow=False)):
                # A fresh mtime (not copy2's), so that make rebuilds from it even when the copy
                # holds objects built later than the source was last edited.
                shutil.copy(a, b)
    for folder, dirs, files in os.walk(dst, topdown=False):
        for name in files + dirs:
            p = os.path.normpath(os.path.join(folder, name))
            if p not in keep:
                shutil.rmtree(p) if os.path.isdir(p) and not os.path.islink(p) else os.remove(p)


def count_tests(build, regex, log):
    out = subprocess.run(['ctest', '-N', '-R', regex], cwd=build, capture_output=True, text=True)
    with open(log, 'a') as f:
        f.write(out.stdout)
    for line in out.stdout.splitlines():
        if line.startswith('Total Tests:'):
            return int(line.split(':')[1])
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('list', nargs='?', default=os.path.join(ROOT, 'tests', 'mutants.tsv'))
    ap.add_argument('--list', dest='show', action='store_true', help='print the mutants and exit')
    ap.add_argument('--only', action='append', default=[], help='run only this mutant (repeatable)')
    ap.add_argument('--work', default=os.path.join(ROOT, 'build-mutants'),
                    help='scratch folder (default build-mutants/)')
    ap.add_argument('--timeout', type=int, default=900, help='seconds per test run')
    ap.add_argument('--ref', help='check this git commit (e.g. HEAD) instead of the working tree')
    args = ap.parse_args()

    mutants = read_list(args.list)
    if args.only:
        unknown = set(args.only) - {m.name for m in mutants}
        if unknown:
            sys.exit(f'unknown mutant(s): {", ".join(sorted(unknown))}; '
                     f'valid: {", ".join(m.name for m in mutants)}')
        mutants = [m for m in mutants if m.name in args.only]
    if args.show:
        for m in mutants:
            where = f'[{" ".join(m.targets)}] ' if m.targets else ''
            print(f'{m.name}\t{m.file}\t{m.text!r} -> {m.replacement!r}\t{where}{m.tests}')
        print(f'{len(mutants)} mutants')
        return 0

    src = os.path.join(args.work, 'src')
    build = os.path.join(args.work, 'build')
    log = os.path.join(args.work, 'mutation-check.log')
    os.makedirs(args.work, exist_ok=True)
    open(log, 'w').close()
    if args.ref:
        print(f'exporting {args.ref} to {src}; log in {log}', flush=True)
        export = os.path.join(args.work, 'export')
        if os.path.exists(export):
            shutil.rmtree(export)
        os.makedirs(export)
        archive = subprocess.run(['git', '-C', ROOT, 'archive', args.ref], capture_output=True)
        if archive.returncode != 0:
            sys.exit(f'git archive {args.ref}: {archive.stderr.decode().strip()}')
        subprocess.run(['tar', '-x', '-C', export], input=archive.stdout, check=True)
        sync_tree(export, src)
        shutil.rmtree(export)
    else:
        print(f'copying the working tree to {src}; log in {log}', flush=True)
        sync_tree(ROOT, src)
    jobs = str(os.cpu_count() or 2)
    if run(['cmake', '-S', src, '-B', build, '-DCMAKE_BUILD_TYPE=Release',
            '-DLIGHTGUIDE_BUILD_TESTS=ON', '-DLIGHTGUIDE_BUILD_BENCH=OFF'], src, log) != 0:
        print('configure failed; see the log', file=sys.stderr)
        return 2
    print('building the unmutated tree', flush=True)
    if run(build_cmd(build, jobs), src, log) != 0:
        print('the unmutated tree does not build; see the log', file=sys.stderr)
        return 2

    # Baseline: every test a mutant names must pass on the unmutated program.
    regexes = sorted({m.tests for m in mutants})
    combined = '|'.join(f'({r})' for r in regexes)
    print('baseline: running the named tests on the unmutated build', flush=True)
    rc = run(['ctest', '-R', combined, '-j', jobs, '--timeout', str(args.timeout),
              '--output-on-failure'], build, log)
    if rc != 0:
        print(f'baseline failed (ctest {rc}); see {log}', file=sys.stderr)
        return 2

    results = []
    for m in mutants:
        t0 = time.time()
        path = os.path.join(src, m.file)
        verdict, why = None, ''
        if not os.path.isfile(path):
            verdict, why = 'NOT APPLICABLE', 'file missing'
        else:
            original = open(path, encoding='utf-8').read()
            hits = original.count(m.text)
            if hits != 1:
                verdict, why = 'NOT APPLICABLE', f'text found {hits} times'
            elif count_tests(build, m.tests, log) == 0:
                verdict, why = 'NOT APPLICABLE', f'no test matches "{m.tests}"'
        if verdict is None:
            with open(log, 'a') as f:
                f.write(f'\n===== mutant {m.name} =====\n')
            try:
                with open(path, 'w', encoding='utf-8') as f:
                    f.write(original.replace(m.text, m.replacement, 1))
                if run(build_cmd(build, jobs, m.targets), src, log) != 0:
                    verdict, why = 'NOT APPLICABLE', 'does not compile'
                else:
                    rc = run(['ctest', '-R', m.tests, '-j', jobs, '--timeout', str(args.timeout)],
                             build, log, timeout=args.timeout * 4)
                    verdict = 'SURVIVED' if rc == 0 else 'KILLED'
                    why = 'tests timed out' if rc == 'timeout' else ''
            finally:
                with open(path, 'w', encoding='utf-8') as f:
                    f.write(original)
        dt = time.time() - t0
        results.append(verdict)
        print(f'{verdict:<15} {m.name:<40} {dt:6.0f} s  {why}', flush=True)

    # Leave the scratch build unmutated (the last restore may not be built yet).
    run(build_cmd(build, jobs), src, log)
    killed = results.count('KILLED')
    survived = results.count('SURVIVED')
    na = results.count('NOT APPLICABLE')
    print(f'total: {len(results)} mutants, {killed} killed, {survived} survived, '
          f'{na} not applicable')
    return 0 if killed == len(results) else 1


if __name__ == '__main__':
    sys.exit(main())
