"""The one shape of the trajectory fixtures: who made them, from what, with which seed."""

import json


def write(out, generator, reference, seed, dofs, cases):
    """Writes `cases` to the JSON file `out` under the fixture header and says so."""
    doc = {
        "generator": generator,
        "reference": reference,
        "seed": seed,
        "dofs": dofs,
        "cases": cases,
    }
    out.write_text(json.dumps(doc, indent=1) + "\n")
    print(f"wrote {len(cases)} cases to {out}")
