#!/usr/bin/env python3
"""The evomotion REPL on a pseudo-terminal: Tab completes keywords (#:tournam -> #:tournament)
and, as Guile's readline does, names (make-expression-ta -> make-expression-task).
Usage: repl-complete.py EVOMOTION. Exits 1 on the first failure."""
import os, pty, select, sys, time

def session(evomotion, typed):
    """What the REPL echoes after TYPED (bytes) is typed at its first prompt."""
    pid, fd = pty.fork()
    if pid == 0:
        os.environ['TERM'] = 'dumb'
        os.execv(evomotion, [evomotion])
    def read_until(pattern, timeout):
        out, end = b'', time.time() + timeout
        while time.time() < end and pattern not in out:
            r, _, _ = select.select([fd], [], [], 0.2)
            if r:
                try:
                    out += os.read(fd, 4096)
                except OSError:
                    break
        return out
    greeting = read_until(b'> ', 60)
    if b'> ' not in greeting:
        print('FAIL: no prompt within 60 s:', greeting[-300:])
        sys.exit(1)
    os.write(fd, typed)
    echo = read_until(b'\x00never', 3)
    os.write(fd, b'\x15\x04')          # clear the line, then Ctrl-D quits
    read_until(b'\x00never', 1)
    try:
        os.kill(pid, 9)
    except ProcessLookupError:
        pass
    os.waitpid(pid, 0)
    return echo

def main():
    evomotion = sys.argv[1]
    checks = [(b'(evolve walk-task #:tournam\t', b'#:tournament', 'a keyword of evolve'),
              (b'(make-task #:beam-hei\t', b'#:beam-height', 'a task setting, a keyword of make-task'),
              (b'(make-expression-ta\t', b'make-expression-task', 'a procedure name, as before')]
    for typed, expected, what in checks:
        echo = session(evomotion, typed)
        if expected not in echo:
            print(f'FAIL: Tab after {typed!r} ({what}): expected {expected!r} in the echo, got {echo[-200:]!r}')
            sys.exit(1)
        print(f'ok: {typed!r} completes to {expected.decode()} ({what})')

main()
