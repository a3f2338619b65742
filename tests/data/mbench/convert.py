#!/usr/bin/env python3
"""Convert the Manchester contact benchmark's profiles and CONTACT's reference output (as shipped
with CONTACT, https://github.com/eve70a/CONTACT, examples/) into the files of this folder.

Usage: convert.py CONTACT_EXAMPLES_DIR   (writes wheel-s1002.csv, rail-uic60-1in40.csv,
contact_reference.csv here). See README.md for the conventions.
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
MM = 25.4


def points(path):
    """The (y, z) rows of a SIMPACK .prw/.prr file: every line of exactly two numbers."""
    out = []
    for line in open(path):
        t = line.split()
        if len(t) == 2:
            try:
                out.append((float(t[0]), float(t[1])))
            except ValueError:
                pass
    return out


def write_profile(name, header, rows):
    with open(os.path.join(HERE, name), "w") as f:
        f.write(header)
        f.write("y_in,z_in\n")
        for y, z in sorted(rows):
            f.write("%.7f,%.7f\n" % (y, z))


def cases(path):
    """Per case of a CONTACT .ref_out: the wheelset's shift and roll, and each patch's contact
    reference point in track coordinates (y, contact angle) and on the wheel (y)."""
    lines = open(path).read().split("\n")
    out = []
    for i, l in enumerate(lines):
        if l.strip().startswith("S_WS") and "Y_WS" in l:
            v = lines[i + 1].split()
            out.append({"y": float(v[1]), "z": float(v[2]), "roll": float(v[3]), "yaw": float(v[4]), "patches": []})
        if "XCP(TR)" in l and "DELTCP" in l:
            v = lines[i + 1].split()
            w = lines[i + 4].split()
            out[-1]["patches"].append({"ytr": float(v[1]), "delta": float(v[3]), "yw": float(w[1])})
        if l.strip().startswith("FN ") and "FX" in l and "FS" in l:
            out[-1]["patches"][-1]["fn"] = float(lines[i + 1].split()[0])
            out[-1]["patches"][-1]["approach"] = float(lines[i + 3].split()[3])
    return out


def main(src):
    # the wheel file is flagged mirror.y = 1 (its flange at +y): y = -y_file; z_file is down,
    # i.e. a larger radius, which is simcar's z for a wheel
    w = points(os.path.join(src, "MBench_S1002_v3.prw"))
    write_profile("wheel-s1002.csv",
                  "# S1002 wheel of the Manchester contact benchmark, from CONTACT's examples/MBench_S1002_v3.prw\n"
                  "# (Apache-2.0, LICENSE-CONTACT): y = -y_file / 25.4 (the file is mirrored), z = z_file / 25.4.\n",
                  [(-y / MM, z / MM) for y, z in w])
    # the rail file is a right rail, already at 1:40, + field side: y = y_file; z_file is down
    r = points(os.path.join(src, "MBench_UIC60_v3.prr"))
    write_profile("rail-uic60-1in40.csv",
                  "# UIC60 rail inclined at 1:40, Manchester contact benchmark, from CONTACT's examples/MBench_UIC60_v3.prr\n"
                  "# (Apache-2.0, LICENSE-CONTACT): y = y_file / 25.4 (a right rail, + field side), z = -z_file / 25.4.\n",
                  [(y / MM, -z / MM) for y, z in r])
    # CONTACT moves the wheelset toward its right rail: its right wheel flanges
    left = cases(os.path.join(src, "mbench_a22_left.ref_out"))
    right = cases(os.path.join(src, "mbench_a22_right.ref_out"))
    with open(os.path.join(HERE, "contact_reference.csv"), "w") as f:
        f.write("# CONTACT's reference output for the Manchester benchmark case A-2.2 (examples/mbench_a22_left.ref_out,\n"
                "# mbench_a22_right.ref_out): per lateral shift, the contact reference point of the flanging wheel\n"
                "# (CONTACT's right wheel) and of the other wheel (its left), in mm and rad, distances from the\n"
                "# track centre line; angles as magnitudes; the wheelset's prescribed roll and yaw (magnitudes) and\n"
                "# its height above the centred position (mm, up); the flanging wheel's normal force (N) and\n"
                "# elastic approach (mm) in CONTACT's solution. See README.md.\n")
        f.write("y_mm,yaw_rad,roll_rad,rise_mm,flanging_lateral_mm,flanging_angle_rad,flanging_wheel_y_mm,"
                "other_lateral_mm,other_angle_rad,other_wheel_y_mm,flanging_normal_N,flanging_approach_mm\n")
        z0 = left[0]["z"]
        for cl, cr in zip(left, right):
            pf, po = cr["patches"][0], cl["patches"][0]
            f.write("%.2f,%.4e,%.4e,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.5g,%.4e\n" % (
                cl["y"], abs(cl["yaw"]), abs(cl["roll"]), z0 - cl["z"], abs(pf["ytr"]), abs(pf["delta"]), pf["yw"],
                abs(po["ytr"]), abs(po["delta"]), -po["yw"], pf["fn"], pf["approach"]))


if __name__ == "__main__":
    main(sys.argv[1])
