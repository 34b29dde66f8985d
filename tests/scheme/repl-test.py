#!/usr/bin/env python3
"""tests/scheme/repl-test.py EVOMOTION: evomotion's REPL in a pseudo-terminal (docs/scheme.md,
"The REPL"): an evomotion error is printed without Guile's internal frame and leaves the REPL
at its prompt with the session's definitions; another error enters an error level that says
how to leave it, and ,q leaves it; ,q at the top level asks first (n keeps the session, y
quits); procedures print with their arguments; ,describe documents record accessors;
,evomotion and ,help evomotion list the entry points."""
import os, pty, re, select, sys, time

exe = sys.argv[1]
failures = []


def check(name, ok):
    print(("ok   " if ok else "FAIL ") + name)
    if not ok:
        failures.append(name)


pid, fd = pty.fork()
if pid == 0:
    os.environ["TERM"] = "dumb"
    os.environ.pop("INSIDE_EMACS", None)
    os.execv(exe, [exe])

buf = b""


def read_until(pattern, timeout=30):
    """Read the terminal until PATTERN (a regex on the text read since the last call) matches;
    returns that text."""
    global buf
    end = time.time() + timeout
    while time.time() < end:
        text = buf.decode(errors="replace")
        if re.search(pattern, text):
            buf = b""
            return text
        r, _, _ = select.select([fd], [], [], 0.2)
        if r:
            try:
                chunk = os.read(fd, 65536)
            except OSError:
                break
            if not chunk:
                break
            buf += chunk
    text = buf.decode(errors="replace")
    buf = b""
    return text


TOP = r"scheme@\(guile-user\)> $"
LEVEL1 = r"scheme@\(guile-user\) \[1\]> $"


def send(line, until=TOP, timeout=30):
    os.write(fd, (line + "\n").encode())
    return read_until(until, timeout)


start = read_until(TOP, 60)
check("the REPL starts and mentions ,evomotion", ",evomotion" in start)
send("(define kept 41)")
out = send("(evolve 5)")
check("an evomotion error prints its message", "In procedure evolve: the first argument must be a task, not 5" in out)
check("without Guile's internal frame", "boot-9" not in out and "raise-exception" not in out)
check("and enters no error level", re.search(TOP, out) is not None and "[1]" not in out)
out = send("(+ kept 1)")
check("the session's definitions are kept", "= 42" in out)
out = send("evolve")
# (the required argument's name shows as _ when the modules run interpreted, as in the sanitizer build)
check("evolve prints with its arguments", re.search(r"#<procedure evolve \((task|_) #:key pop generations seed", out) is not None)
out = send(",describe result-best")
check(",describe result-best documents it", "best controller of the last generation" in out)
out = send(",describe evolve")
check(",describe evolve names its keywords and defaults", "#:pop individuals (default 500)" in out)
out = send(",evomotion")
check(",evomotion lists the entry points", "(evaluate C [TASK])" in out and "(evolve TASK" in out)
check("and says how to leave an error level", ",q or Ctrl-D leaves it" in out)
out = send(",help")
check(",help lists the evomotion group", "help evomotion" in out)
out = send("(car 5)", LEVEL1)
check("a Guile error enters an error level", re.search(LEVEL1, out) is not None)
check("saying how to leave it", ",q (or Ctrl-D) leaves this level" in out)
check("its message names the user's error, not boot-9", "In procedure car" in out and "boot-9" not in out)
out = send(",q")
check(",q at an error level returns to the top level", re.search(TOP, out) is not None)
out = send(",q", r"\[y/N\] $")
check(",q at the top level asks first", "Quit evomotion?" in out)
out = send("n")
check("n keeps the session", "Not quitting." in out)
out = send("(+ kept 2)")
check("with its definitions", "= 43" in out)
os.write(fd, b",q\n")
read_until(r"\[y/N\] $")
os.write(fd, b"y\n")
_, status = os.waitpid(pid, 0)
check("y quits (status 0)", os.WIFEXITED(status) and os.WEXITSTATUS(status) == 0)

print("repl test: %s" % ("passed" if not failures else "FAILED: " + "; ".join(failures)))
sys.exit(1 if failures else 0)
