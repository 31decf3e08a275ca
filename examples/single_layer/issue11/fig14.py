#!/usr/bin/env python3
"""Fig. 14 rows from single-layer runs beside the study's (issue 11, ssthk21).

    python3 examples/single_layer/issue11/fig14.py OUT.json LABEL=RUN_DIR [LABEL=RUN_DIR ...]

RUN_DIR is run.sh's --out (it holds run/summary.json and weft.log). Writes OUT.json with, per
run, the figures of the study's table (broken yarns, sequence, ti, tp, zi, zp, epmax) and the
residual velocity, energy absorbed, worst energy error, end time, perforation, cycles and wall
time, beside the study's case of the same FSk (study.json), and prints the markdown rows.
"""
import json
import os
import re
import sys

here = os.path.dirname(os.path.abspath(__file__))


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    study = {round(c["fsk"], 3): c for c in json.load(open(os.path.join(here, "..", "study.json")))["cases"]}
    rows = []
    for arg in argv[2:]:
        label, _, d = arg.partition("=")
        if not d:
            sys.exit(f"fig14.py: '{arg}' is not LABEL=RUN_DIR")
        s = json.load(open(os.path.join(d, "run", "summary.json")))
        log = open(os.path.join(d, "weft.log")).read()
        cyc = re.findall(r"normal termination after (\d+) cycles", log)
        wall = re.findall(r"weft run exit 0, ([0-9.]+) s wall on (\d+) thread", log)
        e = s["energy"]
        us = lambda v: None if v is None else round(v * 1e6, 2)
        mm = lambda v: None if v is None else round(v * 1e3, 2)
        r = {
            "label": label,
            "fsk": s["fsk"],
            "broken": s["broken_yarns"]["count"],
            "sequence": s["broken_yarns"]["sequence"],
            "ti_us": us(s.get("ti")), "tp_us": us(s.get("tp")),
            "zi_mm": mm(s.get("zi")), "zp_mm": mm(s.get("zp")),
            "epmax": round(s["bullet"]["epmax"]["value"], 3),
            "perforated": s["perforated"], "t_through_us": us(s.get("t_through")),
            "end_time_us": us(s["end_time"]),
            "v_end_m_s": round(s["residual_velocity"], 1),
            "absorbed_J": round(e["absorbed"], 2),
            "energy_error_max": e["energy_error_abs_max"],
            "t_first_yarn_erosion_us": us(s.get("t_first_yarn_erosion")),
            "eroded_yarn_elements": s["eroded_yarn_elements"],
            "cycles": int(cyc[-1]) if cyc else None,
            "wall_s": float(wall[-1][0]) if wall else None, "threads": int(wall[-1][1]) if wall else None,
            "study": study.get(round(s["fsk"], 3)),
        }
        rows.append(r)
    json.dump({"what": "single layer, Fig. 14 (issue 11, ssthk21): woven and impacted under *CONTROL_CONTACT SSTHK 0",
               "command": "bash examples/single_layer/run.sh --fsk FSK --threads 1 (see the README)",
               "runs": rows}, open(argv[1], "w"), indent=1)
    print("| FSk | | sequence | broken | ti us | tp us | zi mm | zp mm | epmax | v at end m/s | absorbed J | energy error max | perforated |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        st = r["study"]
        if st:
            print(f"| {r['fsk']:g} | study | {st['sequence']} | {st['broken']} | {st['ti']*1e6:.1f} | {st['tp']*1e6:.1f} | "
                  f"{st['zi']*1e3:.2f} | {st['zp']*1e3:.2f} | {st['epmax']} | - | - | - | yes |")
        f = lambda v: "-" if v is None else f"{v:g}"
        perf = f"yes ({r['t_through_us']:.0f} us)" if r["perforated"] else f"no (by {r['end_time_us']:.0f} us)"
        print(f"| | {r['label']} | {r['sequence'] or '(none)'} | {r['broken']} | {f(r['ti_us'])} | {f(r['tp_us'])} | "
              f"{f(r['zi_mm'])} | {f(r['zp_mm'])} | {r['epmax']} | {r['v_end_m_s']} ({r['end_time_us']:.0f} us) | "
              f"{r['absorbed_J']} | {r['energy_error_max']:.1e} | {perf} |")


if __name__ == "__main__":
    main(sys.argv)
