#!/usr/bin/env python3
"""Writes models/poses/forms-handy.json: a third signer's letters as forms.

The forms are handy.js's recorded ASL letters (one person, a headset's
optical hand tracker, MIT licence: models/poses/handy-LICENSE), converted to
the rig's joint angles by `sleight letters convert` (inverse kinematics, the
mean of the left- and right-hand recordings), each named LETTER~handy and
signed in the library letter's own wrist orientation (the recordings carry
none the rig can use). Where the converted thumb runs deep into a finger
(i, m, n and t, where the tracker is known to be poor), `letters convert`
has already moved it out, as little as it takes.

  build/sleight letters convert --handy ../shared/data/poses/handy-poses.json --out raw.json
  python3 scripts/handy_forms.py raw.json models/poses/library.json models/poses/forms-handy.json
"""
import json
import sys


def main(raw_path, library_path, out_path):
    library = {p["name"]: p for p in json.load(open(library_path))["poses"]}
    forms = []
    for pose in json.load(open(raw_path))["poses"]:
        name = pose["name"]
        letter = library.get(name)
        if letter is None or letter["kind"] != "letter":
            continue
        form = {"name": name + "~handy", "kind": "letter", "hand": "right"}
        if "wrist" in letter:
            form["wrist"] = letter["wrist"]
        form["angles_deg"] = pose["angles_deg"]
        form["notes"] = ("handy.js 'asl %s' (MIT) by inverse kinematics, "
                         "in the library letter's wrist orientation" % name)
        forms.append(form)
    out = {"format": "sleight-pose-library", "version": 1, "poses": forms}
    with open(out_path, "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    print("%d forms written to %s" % (len(forms), out_path))


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit("usage: handy_forms.py RAW.json LIBRARY.json OUT.json")
    main(*sys.argv[1:])
