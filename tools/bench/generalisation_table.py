#!/usr/bin/env python3
"""The table of `tools/bench/estimator --generalisation`, from the eval folders it wrote.

usage: generalisation_table.py OUT NAME...   (OUT/sets/NAME the rendered set, OUT/eval/NAME_rgbd
and NAME_rgb the `berrysynth eval` folders)

Prints one row per test set (RGB-D and RGB: mean, median, p90, under 10 / 20 deg, n, dropped,
and the mean with boxes jittered by 10 %), the targets of issue 23 checked against the paper
test (in-distribution), and breakdowns of the errors by asset source, shape class, visibility
and length/width, read from each set's annotations.json and the eval's predictions.json (an
independent join: nothing here reuses berrysynth's code). Length/width is the annotation's
fruit.length_m / fruit.width_m for every source: the width is the fruit's extent across its
axis, sepals included where it has some, so a calyxed berry counts rounder than its body.
"""
import json
import os
import statistics
import sys


def load(path):
    with open(path) as f:
        return json.load(f)


def summary(errors):
    if not errors:
        return None
    return {"n": len(errors), "mean": statistics.fmean(errors), "median": statistics.median(errors)}


def fruit_facts(set_dir):
    """annotation id -> (source, shape, visib_fract, length/width) of every fruit annotation."""
    data = load(os.path.join(set_dir, "annotations.json"))
    fruit_category = next(c["id"] for c in data["categories"] if c["name"] == "strawberry")
    facts = {}
    for a in data["annotations"]:
        if a["category_id"] != fruit_category:
            continue
        asset = a.get("asset", "")
        fruit = a.get("fruit", {})
        if asset.startswith("procedural:"):
            source, shape = "procedural", fruit.get("shape", "?")
        elif asset.startswith("elsewhere/"):  # scenes/test/elsewhere's meshes, by format
            source, shape = "made elsewhere (%s)" % os.path.splitext(asset)[1][1:], os.path.basename(asset)
        else:
            source, shape = "mesh file", os.path.basename(asset)
        aspect = fruit["length_m"] / fruit["width_m"] if "length_m" in fruit else None
        facts[a["id"]] = (source, shape, a.get("visib_fract", 1.0), aspect)
    return facts


def breakdown(title, groups):
    rows = [(k, summary(v)) for k, v in sorted(groups.items(), key=lambda kv: str(kv[0]))]
    rows = [(k, s) for k, s in rows if s]
    if len(rows) < 2:
        return
    print("    by %s: " % title + "; ".join("%s n %d mean %.1f" % (k, s["n"], s["mean"]) for k, s in rows))


def main():
    out, names = sys.argv[1], sys.argv[2:]
    metrics = {}
    for name in names:
        for modality in ("rgbd", "rgb"):
            path = os.path.join(out, "eval", "%s_%s" % (name, modality), "metrics.json")
            if os.path.exists(path):
                metrics[name, modality] = load(path)

    def cell(name, modality):
        m = metrics.get((name, modality))
        if m is None or m["n"] == 0:
            return "%5s %6s %5s %4s %4s %9s" % ("-", "-", "-", "-", "-", "-")
        j10 = next((j for j in m["box_jitter"] if abs(j["jitter"] - 0.1) < 1e-9), None)
        return "%5.1f %6.1f %5.1f %3.0f%% %3.0f%% %9s" % (
            m["mean_deg"], m["median_deg"], m["p90_deg"], 100 * m["acc_10deg"],
            100 * m["acc_20deg"], "%.1f" % j10["mean_deg"] if j10 and j10["n"] else "-")

    head = "%5s %6s %5s %4s %4s %9s" % ("mean", "median", "p90", "<10", "<20", "jitter10")
    print("%-18s %5s %7s | %-*s | %s" % ("", "", "", len(head), "RGB-D", "RGB"))
    print("%-18s %5s %7s | %s | %s" % ("test set", "n", "dropped", head, head))
    for name in names:
        m = metrics.get((name, "rgbd")) or metrics.get((name, "rgb"))
        if m is None:
            continue
        dropped = m["dropped_visib_fract"] + m["dropped_area"]
        print("%-18s %5d %7d | %s | %s" % (name, m["n"], dropped, cell(name, "rgbd"), cell(name, "rgb")))

    print("\nthe paper (Wagner et al., ICRA 2021; their own Gazebo test set, not these): "
          "RGB-D mean 22.1, median 18.8; RGB mean 29.7, median 24.6 deg")
    print("conditions: crops from ground-truth boxes (jitter10: each edge moved by up to 10 % of the "
          "box's size), depth centred on the box's central half as predict does; fruit under "
          "min_visib_fract or min_area_px dropped (counted)")

    paper = {mod: metrics.get(("paper", mod)) for mod in ("rgbd", "rgb")}
    speed = ["%s %.2f ms batch 1 (<= 3: %s), %.0f berries/s batch 64" % (
        mod, m["ms_per_sample_batch1"], "ok" if m["ms_per_sample_batch1"] <= 3 else "MISSED",
        m["samples_per_s_batch64"]) for mod, m in paper.items() if m]
    print("inference on the paper set: " + "; ".join(speed))
    print("\ntargets (issue 23; in-distribution = paper):")
    for name in names:
        for mod, limit in (("rgbd", 12), ("rgb", 15)):
            m = metrics.get((name, mod))
            if m is None or m["n"] == 0:
                continue
            notes = []
            if name == "paper":
                lim = 11 if mod == "rgbd" else 15
                notes.append("paper test <= %d: %s" % (lim, "ok" if m["mean_deg"] <= lim else "MISSED"))
            elif "bare" not in name:
                notes.append("<= %d: %s" % (limit, "ok" if m["mean_deg"] <= limit else "MISSED"))
                if paper[mod]:
                    ratio = m["mean_deg"] / paper[mod]["mean_deg"]
                    notes.append("%.2fx in-distribution (<= 1.5: %s)" % (ratio, "ok" if ratio <= 1.5 else "MISSED"))
            j10 = next((j for j in m["box_jitter"] if abs(j["jitter"] - 0.1) < 1e-9), None)
            if j10 and j10["n"]:
                ratio = j10["mean_deg"] / m["mean_deg"]
                notes.append("jitter10 %.2fx (<= 1.3: %s)" % (ratio, "ok" if ratio <= 1.3 else "MISSED"))
            print("  %-18s %-5s %s" % (name, mod, "; ".join(notes)))

    print("\nbreakdowns (mean error, deg):")
    for name in names:
        set_dir = os.path.join(out, "sets", name)
        facts = fruit_facts(set_dir)
        for mod in ("rgbd", "rgb"):
            path = os.path.join(out, "eval", "%s_%s" % (name, mod), "predictions.json")
            if not os.path.exists(path):
                continue
            by = {"source": {}, "shape": {}, "visib_fract": {}, "length/width": {}}
            for p in load(path):
                source, shape, visib, aspect = facts[p["annotation_id"]]
                e = p["error_deg"]
                by["source"].setdefault(source, []).append(e)
                by["shape"].setdefault(shape, []).append(e)
                band = "0.3-0.5" if visib < 0.5 else "0.5-0.7" if visib < 0.7 else "0.7-0.9" if visib < 0.9 else "0.9-1"
                by["visib_fract"].setdefault(band, []).append(e)
                if aspect is not None:
                    by["length/width"].setdefault(">= 1.1" if aspect >= 1.1 else "< 1.1", []).append(e)
            print("  %s, %s:" % (name, mod))
            for title, groups in by.items():
                breakdown(title, groups)


if __name__ == "__main__":
    main()
