#!/usr/bin/python3
"""`talus plot` on a small synthetic sweep folder (no simulation): every figure is written
as PNG and SVG."""

import json
import os
import subprocess
import sys


def main():
    talus, out = sys.argv[1:3]
    os.makedirs(out, exist_ok=True)
    head = ("run,point,replicate,seed,fill.fraction,status,error,achieved_fill,S,S_ballistic,S_layers,"
            "phi_1,phi_2,phi_3,mass_1,mass_2,mass_3,inserted,in_chute,collected,escaped,wall_time\n")
    pts = ("point,fill.fraction,fill.fraction (value),runs,achieved_fill,S,S_sem,S_ballistic,S_ballistic_sem,"
           "S_layers,S_layers_sem,phi_1,phi_1_sem,phi_2,phi_2_sem,phi_3,phi_3_sem,mass_1,mass_1_sem,mass_2,"
           "mass_2_sem,mass_3,mass_3_sem\n")
    lines, plines = head, pts
    for p, f in enumerate((0.2, 0.4, 0.6)):
        for r in range(2):
            name = f"p{p:03d}_r{r}"
            lines += f"{name},{p},{r},{r + 1},{f},done,,{f},0.05,0.05,0.1,0.35,0.3,0.25,0.01,0.01,0.01,100,0,100,0,1.0\n"
            run = os.path.join(out, "runs", name)
            os.makedirs(run, exist_ok=True)
            with open(os.path.join(run, "summary.json"), "w") as fh:
                json.dump({"fill": {"phi_bar": 0.3}, "small_species": "glass_2mm", "method": "ballistic"}, fh)
            with open(os.path.join(run, "monitor_1.csv"), "w") as fh:
                cols = "count_{0},vs_{0},vt_{0},vn_{0},vs_sd_{0},vt_sd_{0},vn_sd_{0}"
                fh.write("time,phi," + cols.format("glass_2mm") + "," + cols.format("glass_3mm") + "\n")
                for k in range(50):
                    t = 0.01 * k
                    fh.write(f"{t},{0.3 + 0.1 * f * (k % 7) / 7},{k % 5},{t * 3},{0.01 * (k % 3)},0,0.1,0.02,0.01,"
                             f"3,{t * 3.1},0,0,0.1,0.03,0.01\n")
        plines += f"{p},{f},{f},2,{f},0.05,0.01,0.05,0.01,0.1,0.02,0.35,0.01,0.3,0.01,0.25,0.01,0.01,0,0.01,0,0.01,0\n"
    with open(os.path.join(out, "sweep.csv"), "w") as fh:
        fh.write(lines)
    with open(os.path.join(out, "sweep_points.csv"), "w") as fh:
        fh.write(plines)
    r = subprocess.run([talus, "plot", out], capture_output=True, text=True)
    assert r.returncode == 0, (r.stdout, r.stderr)
    for fig in ("phi_per_bin", "segregation_intensity", "bin_masses", "monitor_streamwise_velocity",
                "monitor_transverse_velocity", "monitor_phi"):
        for ext in ("png", "svg"):
            path = os.path.join(out, f"{fig}.{ext}")
            assert os.path.getsize(path) > 2000, path
    print("plot: 6 figures as PNG and SVG")


if __name__ == "__main__":
    main()
