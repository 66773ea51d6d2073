"""The mutation score per module, from mutmut's results (docs/testing.md).

    python -m mutmut run && python tests/mutation_score.py [EQUIVALENT_LIST]

Score = caught / (caught + survived + no tests), caught: killed, timed out or crashed the tests;
equivalent mutants left out: they are
named, one per line with the reason after a '#', in tests/equivalent_mutants.txt.
"""
import subprocess
import sys
from collections import Counter, defaultdict
from pathlib import Path

EQUIVALENT = Path(__file__).with_name("equivalent_mutants.txt")


def main():
    equivalent = set()
    if EQUIVALENT.exists():
        equivalent = {line.split("#")[0].strip() for line in EQUIVALENT.read_text().splitlines()
                      if line.split("#")[0].strip()}
    out = subprocess.run([sys.executable, "-m", "mutmut", "results", "--all", "true"], capture_output=True,
                         text=True, check=True).stdout
    counts = defaultdict(Counter)
    for line in out.splitlines():
        if ":" not in line:
            continue
        name, status = (s.strip() for s in line.rsplit(":", 1))
        module = name.split(".x_", 1)[0] if ".x_" in name else name.rsplit(".", 1)[0]
        counts[module]["equivalent" if name in equivalent else status] += 1
    print("| module | mutants | caught | survived | no tests | equivalent | score |\n|---|---|---|---|---|---|---|")
    total = Counter()
    for module, c in sorted(counts.items()):
        total.update(c)
        print(row(module, c))
    print(row("**all**", total))


def row(name, c):
    # a mutant that times out or crashes the tests' process (a segfault: a wrong ctypes call) is caught
    caught = c["killed"] + c["timeout"] + c["segfault"]
    judged = caught + c["survived"] + c["no tests"] + c["suspicious"]
    score = f"{100 * caught / judged:.1f} %" if judged else "-"
    return (f"| {name} | {sum(c.values())} | {caught} | {c['survived']} | {c['no tests']} | "
            f"{c['equivalent']} | {score} |")


if __name__ == "__main__":
    main()
