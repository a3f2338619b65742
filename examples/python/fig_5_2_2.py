#!/usr/bin/env python3
"""Fig. 5.2-2 of the 1983 report, "Lateral Forces - Wheelset 1 - Truck A": the lateral forces
on both wheels of the leading axle in the report's sample run (5 deg curve, 1.5 in outward
cusps on the high rail, gauge 56.5-58.0 in, 15 mph, balanced, mu 0.5, new wheels) against
distance along the track. The left wheel is the lead outer wheel (a right-hand curve); its
peaks follow the outer rail's joints.

    PYTHONPATH=build/python python3 examples/python/fig_5_2_2.py [OUT.png]
"""
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402

import simcar  # noqa: E402


def main(out_png="fig_5_2_2.png"):
    scenario = simcar.load_scenario()  # the defaults are the report's sample run
    result = simcar.run(scenario, output_interval_s=0.005,
                        channels=["axle1_left_lateral_force_lbf", "axle1_right_lateral_force_lbf"])
    ch = result.channels
    track = scenario.to_dict()["track"]
    rail_ft = track["rail_length_ft"]
    lead_in = track["lead_in_rail_lengths"]

    fig, ax = plt.subplots(figsize=(10, 4.5), constrained_layout=True)
    ax.plot(ch["distance_ft"], ch["axle1_left_lateral_force_lbf"] / 1000, label="left (outer) wheel", lw=1.2)
    ax.plot(ch["distance_ft"], ch["axle1_right_lateral_force_lbf"] / 1000, label="right (inner) wheel", lw=1.0)
    # the outer (left) rail's joints: the cusps start at the end of the lead-in, one a rail length
    # (staggered joints; docs/track.md)
    end = ch["distance_ft"][-1]
    k = lead_in
    while k * rail_ft <= end:
        ax.axvline(k * rail_ft, color="0.6", lw=0.6, ls=":")
        k += 1
    peak = result.peaks["axle1_left_lateral_force_lbf"]
    ax.plot([peak["max_at_ft"]], [peak["max"] / 1000], "v", color="C0")
    ax.annotate("peak %.1f kips at %.0f ft" % (peak["max"] / 1000, peak["max_at_ft"]),
                (peak["max_at_ft"], peak["max"] / 1000), textcoords="offset points", xytext=(6, 4), fontsize=8)
    ax.set_xlabel("distance of axle 1 along the track, ft")
    ax.set_ylabel("lateral force on the rail, kips (+ toward the left)")
    ax.set_title("Fig. 5.2-2: lateral forces, wheelset 1, truck A (simcar %s; dotted: outer rail joints)" %
                 simcar.version(), fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)
    fig.savefig(out_png, dpi=120)
    print("wrote %s: peak lead outer wheel lateral force %.0f lbf at %.1f ft" %
          (out_png, peak["max"], peak["max_at_ft"]))


if __name__ == "__main__":
    main(*sys.argv[1:2])
