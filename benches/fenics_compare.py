#!/usr/bin/env python3
"""snapcap's solid against legacy FEniCS on the reference cap, as whole processes in one
run: kappa_c at about 1e-4 and 3e-5 relative accuracy (the coarsest meshes of each code
that reach them, found by the mesh studies in docs/VALIDATION.md), each process timed
from its start to its exit, best of three.

    cargo build --release
    apt-get install python3-dolfin          # not installed by the project
    python3 benches/fenics_compare.py [--repeat N]

The accuracy is measured against kappa_c = 0.10235303554 1/mm (snapcap's 4 x 160 mesh,
which the FEniCS series reaches to 1.4e-5 at 3 x 300). snapcap runs with
`--no-error-estimate --stop-at-fold` (kappa_c alone, as the FEniCS script computes it).
"""

import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
KAPPA_REF = 0.10235303554

# (target accuracy, snapcap mesh n_thick x n_merid, FEniCS mesh n_thick x n_merid)
RUNS = [
    ("1e-4", (2, 21), (2, 110)),
    ("3e-5", (2, 27), (4, 200)),
]


def timed(cmd):
    t0 = time.time()
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return time.time() - t0, json.loads(out.strip().splitlines()[-1])


def main():
    repeat = 3
    if "--repeat" in sys.argv:
        repeat = int(sys.argv[sys.argv.index("--repeat") + 1])
    snapcap = os.path.join(ROOT, "target", "release", "snapcap")
    fenics = ["/usr/bin/python3", os.path.join(HERE, "fenics_cap.py")]
    # One unmeasured FEniCS run per mesh compiles and caches its forms (dijitso).
    rows = []
    for target, (st, sm), (ft, fm) in RUNS:
        timed(fenics + [str(ft), str(fm)])
        best = {}
        for name, cmd in [
            ("snapcap", [snapcap, "solid", "--n_thick", str(st), "--n_merid", str(sm),
                         "--no-error-estimate", "--stop-at-fold", "--json"]),
            ("FEniCS", fenics + [str(ft), str(fm)]),
        ]:
            for _ in range(repeat):
                t, rec = timed(cmd)
                if name not in best or t < best[name][0]:
                    best[name] = (t, rec)
        for name, (t, rec) in best.items():
            mesh = "%d x %d" % ((st, sm) if name == "snapcap" else (ft, fm))
            err = abs(rec["kappa_c"] / KAPPA_REF - 1.0)
            rows.append((target, name, mesh, rec.get("unknowns", rec.get("dofs")), rec["kappa_c"], err, t))
    print("| target | code | mesh | unknowns | kappa_c (1/mm) | rel. error | process s |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        print("| %s | %s | %s | %s | %.10f | %.2e | %.2f |" % r)


if __name__ == "__main__":
    main()
