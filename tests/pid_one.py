"""PID 1 for the mutation run's PID namespace (docs/testing.md): runs the command given,
reaps every process the namespace orphans, and exits with the command's status.

    unshare --pid --fork --mount-proc -- python tests/pid_one.py python -m mutmut run

Why: in a new PID namespace the first process is its init, and every orphan (a sandboxed
daemon of test_sandbox.py, a pythonfmu helper) becomes its child. mutmut as that process
waits for any child and meets pids it did not start (seen on 2026-12-24: KeyError in
mutmut/workers/isolation.py's wait_for_result, the run ended at its start)."""
from __future__ import annotations

import os
import signal
import subprocess
import sys


def main(argv: list[str]) -> int:
    if not argv:
        print("usage: python tests/pid_one.py COMMAND [ARG...]", file=sys.stderr)
        return 2
    child = subprocess.Popen(argv)
    for sig in (signal.SIGINT, signal.SIGTERM):  # told to the command, which decides
        signal.signal(sig, lambda s, _frame: child.send_signal(s))
    while True:
        pid, status = os.wait()
        if pid == child.pid:
            return os.waitstatus_to_exitcode(status)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
