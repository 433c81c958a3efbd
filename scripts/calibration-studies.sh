#!/usr/bin/env bash
# Issue 5 item 7: re-fit eta_p for each particle size so that the UCT gives
# q_u = 60 kPa (the paper's Table 3), with both schemes, by running
# examples/calibrate_paper.toml. Writes one record per scheme into
# build/release/studies/ for scripts/gen-verification.sh. About 15 minutes
# on 2 cores for 3 and 2 mm; 1 mm takes hours.
#   scripts/calibration-studies.sh [--sizes "3 2 1"] [--schemes "consistent classic"] [--records-only]
set -euo pipefail
cd "$(dirname "$0")/.."
sizes="3 2"
schemes="consistent classic"
records_only=0
while (($#)); do
  case $1 in
    --sizes) sizes=$2; shift 2 ;;
    --schemes) schemes=$2; shift 2 ;;
    --records-only) records_only=1; shift ;;
    *) echo "usage: $0 [--sizes \"3 2 1\"] [--schemes \"consistent classic\"]" >&2; exit 2 ;;
  esac
done
[[ -x build/release/bin/mpsoil ]] || { echo "build first: cmake --preset release && cmake --build build/release" >&2; exit 2; }
work=build/release/studies/calibration
mkdir -p "$work"
list=$(printf '"%s mm",' $sizes)
for scheme in $schemes; do
  ((records_only)) && break
  echo "== calibration, $scheme scheme, l0 = $sizes mm" >&2
  build/release/bin/mpsoil calibrate examples/calibrate_paper.toml --out "$work/$scheme" --force \
    --set "calibrate.for_each.particle_spacing=[${list%,}]" --set solver.scheme=$scheme >&2 || true
done
/usr/bin/python3 - "$work" build/release/studies <<'PY'
import glob, json, os, sys
work, out = sys.argv[1], sys.argv[2]
paper = {0.003: 17000, 0.001: 10000, 0.0005: 5500}  # the paper's Table 3 (its own code)
for scheme in ["consistent", "classic"]:
    path = f"{work}/{scheme}/summary.json"
    if not os.path.exists(path):
        continue
    s = json.load(open(path))
    table = []
    # The for_each calibrations, then single ones run beside them into
    # <scheme>_<size> folders (e.g. a 1 mm calibration run on its own:
    # mpsoil calibrate examples/calibrate_paper_3mm.toml --set uct.particle_spacing=1mm
    #   --out build/release/studies/calibration/consistent_1mm).
    reports = [f"{work}/{scheme}/{c['report']}/calibration.json" for c in s["calibrations"]]
    reports += sorted(glob.glob(f"{work}/{scheme}_*/calibration.json"))
    for report in reports:
        rep = json.load(open(report))
        c = {"fitted": rep["fitted"], "qu_Pa": rep["best"]["qu_Pa"], "strain_at_qu": rep["best"]["strain_at_qu"],
             "converged": rep["converged"]}
        l0 = rep["particle_spacing_m"]
        table.append({"l0 [mm]": l0 * 1e3, "fitted eta_p [Pa*s]": round(c["fitted"]["plastic_viscosity"]),
                      "q_u [kPa]": c["qu_Pa"] / 1e3 if c["qu_Pa"] else float("nan"),
                      "eps_f [%]": 100 * c["strain_at_qu"] if c["strain_at_qu"] is not None else float("nan"),
                      "trials": rep["trials_run"] + rep["trials_reused"], "converged": c["converged"],
                      "paper eta_p [Pa*s]": paper.get(round(l0, 6), "-"),
                      "wall time [s]": round(rep["wall_time_s"], 1)})
    table.sort(key=lambda t: -t["l0 [mm]"])
    etas = [t["fitted eta_p [Pa*s]"] for t in table]
    spread = (max(etas) / min(etas) - 1) * 100 if etas else float("nan")
    rec = {"case": f"calibration_refit_{scheme}",
           "title": f"Re-fitted eta_p per particle size for q_u = 60 kPa (paper Table 3), {scheme} scheme",
           "quantity": "eta_p that gives q_u = 60 kPa (tau_y = 60 kPa, C_y = 1e-4 fixed)",
           "measured": "; ".join(f"{t['l0 [mm]']:g} mm: {t['fitted eta_p [Pa*s]']} Pa*s ({t['trials']} trials)" for t in table),
           "reference": "paper: 17000 (3 mm), 10000 (1 mm), 5500 (0.5 mm) Pa*s, its own code",
           "error": f"eta_p changes by {spread:.1f} % across the sizes run",
           "tolerance": "q_u within 1 % of 60 kPa, <= 8 trials (calibration)",
           "passed": all(t["converged"] and t["trials"] <= 8 for t in table),
           "notes": "Produced by scripts/calibration-studies.sh (mpsoil calibrate examples/calibrate_paper.toml), "
                    "not part of the test suite. The paper re-fitted 17000 -> 10000 -> 5500 Pa*s (-41 %, -68 %) "
                    "from 3 to 1 to 0.5 mm; here eta_p changes by the 'error' figure between the sizes run. "
                    "Sizes below 2 mm are in the table only when run (scripts/calibration-studies.sh --sizes \"3 2 1\"; a 1 mm trial has 8x the particles of a 2 mm one). "
                    "The two schemes fit different eta_p because they predict different stresses for the "
                    "same soil: the consistent scheme is the one verified against the exact homogeneous "
                    "compression stresses (uct_homogeneous_* above).",
           "table": table}
    with open(f"{out}/calibration_refit_{scheme}.json", "w") as f:
        json.dump(rec, f, indent=2)
print(f"calibration records written to {out}")
PY
