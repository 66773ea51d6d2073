"""Plant each bug of issue 17 once more and count the tests that fail (docs/testing.md).

    python tests/replant_bugs.py [NUMBER ...]      (about 25 min for all on two cores)

Each bug is planted alone in a copy of the project (made in a temporary folder; this
checkout is not touched), and the test files that may see it run there. The bugs are
those that an earlier read of the suite planted and that no test, or only one, saw.
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# number: (what, file, text, planted text, the test files to run)
BUGS = {
    1: ("the heading wrap removed from tracking.tracking_errors", "study/tracking.py",
        "    e[:, 5] = (e[:, 5] + np.pi) % (2 * np.pi) - np.pi\n    e[:, 5][e[:, 5] == -np.pi] = np.pi\n", "",
        ["test_blind_spots.py", "test_maths.py", "test_criteria.py", "test_paper.py", "test_reference_loop.py"]),
    2: ("the harness's determinism check forced true", "study/validation/harness.py",
        "        same = finished and r2.reason is None", "        same = True or finished and r2.reason is None",
        ["test_blind_spots.py"]),
    3: ("claim 2's verdict comparison inverted", "study/claims.py",
        "holds &= max(pa, pd) > pc and max(aa, ad) > ac", "holds &= max(pa, pd) < pc and max(aa, ad) < ac",
        ["test_blind_spots.py", "test_paper.py"]),
    4: ("the PD integral z + e instead of z + lambda e", "fmus/common/control.py",
        "self.z = [z + self.lam * ei for z, ei in zip(self.z, e)]", "self.z = [z + ei for z, ei in zip(self.z, e)]",
        ["test_blind_spots.py", "test_maths.py", "test_controllers.py"]),
    5: ("the current's rotation term dropped from nu' (the equations' form)", "fmus/common/vehicle.py",
        "        return [nu_r_dot[0] + vc_b[1] * r - vc_b[2] * q,\n                nu_r_dot[1] + vc_b[2] * p - vc_b[0] * r,\n"
        "                nu_r_dot[2] + vc_b[0] * q - vc_b[1] * p,",
        "        return [nu_r_dot[0],\n                nu_r_dot[1],\n                nu_r_dot[2],",
        ["test_plant_physics.py", "test_vehicles.py", "test_maths.py"]),
    6: ("the current's rotation term dropped from the plant's integrated form", "fmus/common/vehicle.py",
        "return eta_dot + [n0 + b1 * r - b2 * q, n1 + b2 * p - b0 * r, n2 + b0 * q - b1 * p, n3, n4, n5]",
        "return eta_dot + [n0, n1, n2, n3, n4, n5]",
        ["test_plant_physics.py", "test_reference_loop.py", "test_native.py", "test_maths.py"]),
    7: ("a unit factor of the validation map inverted", "study/validation/suite.py",
        '"factor": port.factor * _at(f, i),', '"factor": _at(f, i) / port.factor,',
        ["test_blind_spots.py", "test_validation.py"]),
}


def replant(number, copy):
    what, file, text, planted, tests = BUGS[number]
    path = copy / file
    source = path.read_text()
    if source.count(text) != 1:
        raise SystemExit(f"{file}: the text of bug {number} is not there once; update tests/replant_bugs.py")
    path.write_text(source.replace(text, planted))
    try:
        r = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                            *[f"tests/{t}" for t in tests]], cwd=copy, capture_output=True, text=True,
                           env={**os.environ, "PYTHONPATH": str(copy)})
    finally:
        path.write_text(source)
    return re.findall(r"^FAILED (\S+)", r.stdout, re.M)


def main(numbers):
    with tempfile.TemporaryDirectory(prefix="replant_") as tmp:
        copy = Path(tmp) / "project"
        shutil.copytree(ROOT, copy, ignore=shutil.ignore_patterns(".venv", ".git", "results", "mutants", "__pycache__"))
        for n in numbers:
            failed = replant(n, copy)
            print(f"{n}. {BUGS[n][0]}: {len(failed)} failing tests")
            for t in failed:
                print(f"   {t}")


if __name__ == "__main__":
    main([int(a) for a in sys.argv[1:]] or sorted(BUGS))
