#!/usr/bin/env python3
"""Cuts a CommonRoad file down to a small seed for fuzz_commonroad: the first few lanelets (bounds
of at most 4 points, references to dropped lanelets removed), a few obstacles of each kind with
short trajectories, and the planning problems (goal lanelets pointed at a kept lanelet). The result
keeps the file's version and structure, so the fuzzer starts from inputs that reach deep into the
reader instead of from megabytes of points. Usage: cut_scenario.py IN.xml OUT.xml"""
import sys
import xml.etree.ElementTree as ET

LANELETS = 3
OBSTACLES_PER_KIND = 2
STATES = 4
POINTS = 4


def cut(src, dst):
    tree = ET.parse(src)
    root = tree.getroot()
    kept_ids = []
    seen = {}
    for el in list(root):
        tag = el.tag
        if tag == "lanelet":
            if len(kept_ids) >= LANELETS:
                root.remove(el)
                continue
            kept_ids.append(el.get("id"))
            for bound in ("leftBound", "rightBound"):
                b = el.find(bound)
                if b is not None:
                    for p in b.findall("point")[POINTS:]:
                        b.remove(p)
        elif tag.endswith("bstacle"):
            seen[tag] = seen.get(tag, 0) + 1
            if seen[tag] > OBSTACLES_PER_KIND:
                root.remove(el)
                continue
            for container in ("trajectory", "occupancySet"):
                c = el.find(container)
                if c is not None:
                    for s in list(c)[STATES:]:
                        c.remove(s)
        elif tag in ("trafficSign", "trafficLight", "intersection"):
            seen[tag] = seen.get(tag, 0) + 1
            if seen[tag] > 2:
                root.remove(el)
    keep = set(kept_ids)
    for el in root.findall("lanelet"):
        for ref in list(el):
            if ref.tag in ("predecessor", "successor", "adjacentLeft", "adjacentRight") and ref.get("ref") not in keep:
                el.remove(ref)
    for goal_lanelet in root.iter("lanelet"):
        if goal_lanelet.get("ref") is not None and goal_lanelet.get("ref") not in keep and kept_ids:
            goal_lanelet.set("ref", kept_ids[0])
    tree.write(dst, encoding="UTF-8", xml_declaration=True)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    cut(sys.argv[1], sys.argv[2])
