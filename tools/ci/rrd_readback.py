#!/usr/bin/env python3
"""Read a wingdiv rerun recording back with rerun's own Python client (issue 7).

Usage (in a virtualenv with `pip install rerun-sdk==0.36.3`):

    python tools/ci/rrd_readback.py wingdiv-out/study.rrd [--expect-mode] [--expect-natural] [--verbose]

It loads the file with `rerun.experimental.RrdReader(path).stream().collect()`, lists the
entity paths with their row counts (the `{group}/{sweep}` subtrees collapsed into one line
each, with the number of entities; `--verbose` lists every path), and prints the vertex counts of the skin meshes
(`Mesh3D:vertex_positions`) of the undeformed ghost, the deformed mode shapes and the
animation. It exits non-zero when the file does not read, when the documented static
entities (`/`, `/study`) are missing, when no U_D series is present, or (with
`--expect-mode`) when there is no mode-shape mesh, a deformed mesh's vertex count differs
from its ghost's, or a box-lift arrow set (`.../aero/box_lift`, Arrows3D:vectors) has not one
arrow per box outline; with `--expect-natural`, when there is no natural-mode animation
(`/animation/natural_{k}/skin`) or one has another vertex count than the divergence animation.
"""

import sys
from collections import defaultdict


def column_lengths(batch, name):
    """Total list length of a column (the instance count over all rows), or 0 if absent."""
    if name not in batch.schema.names:
        return 0
    col = batch.column(batch.schema.get_field_index(name))
    total = 0
    for v in col.to_pylist():
        if v is not None:
            total += len(v)
    return total


def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--")]
    expect_mode = "--expect-mode" in argv
    expect_natural = "--expect-natural" in argv
    verbose = "--verbose" in argv
    known = {"--expect-mode", "--expect-natural", "--verbose"}
    unknown = [a for a in argv[1:] if a.startswith("--") and a not in known]
    if unknown:
        print(f"rrd_readback: unknown option {unknown[0]}\n{__doc__}", file=sys.stderr)
        return 2
    if len(args) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    path = args[0]
    try:
        from rerun.experimental import RrdReader
    except ImportError as e:
        print(f"rrd_readback: cannot import rerun.experimental.RrdReader ({e}): pip install rerun-sdk==0.36.3", file=sys.stderr)
        return 2
    try:
        store = RrdReader(path).stream().collect()
        chunks = list(store.stream().to_chunks())
    except Exception as e:  # the reader raises several error types
        print(f"rrd_readback: {path}: could not read the recording: {e}", file=sys.stderr)
        return 1

    n_chunks = defaultdict(int)
    rows = defaultdict(int)
    static = defaultdict(bool)
    vertices = defaultdict(int)
    triangles = defaultdict(int)
    arrows = defaultdict(int)
    strips = defaultdict(int)
    timelines = defaultdict(set)
    for c in chunks:
        p = str(c.entity_path)
        batch = c.to_record_batch()
        n_chunks[p] += 1
        rows[p] += batch.num_rows
        static[p] |= bool(c.is_static)
        vertices[p] += column_lengths(batch, "Mesh3D:vertex_positions")
        triangles[p] += column_lengths(batch, "Mesh3D:triangle_indices")
        arrows[p] += column_lengths(batch, "Arrows3D:vectors")
        strips[p] += column_lengths(batch, "LineStrips3D:strips")
        for name in batch.schema.names:
            if ":" not in name and not name.startswith("rerun") and name not in ("chunk_id", "row_id"):
                timelines[p].add(name)

    print(f"{path}: {len(chunks)} chunks, {len(n_chunks)} entities")
    # The documented tree: /wing/{group}/{sweep}/... and /plots/*/{group}/{sweep} collapse into
    # one line each (--verbose lists every entity).
    tree = defaultdict(lambda: [0, 0, 0, 0, 0, False])
    for p in n_chunks:
        parts = p.split("/")
        if p.startswith("/wing/") and len(parts) > 4 and not verbose:
            parts[2], parts[3] = "{group}", "{sweep}"
        elif p.startswith("/plots/") and len(parts) > 4 and not verbose:
            parts[3], parts[4] = "{group}", "{sweep}"
        t = tree["/".join(parts)]
        t[0] += 1
        t[1] += rows[p]
        t[2] += vertices[p]
        t[3] += triangles[p]
        t[4] += arrows[p]
        t[5] |= static[p]
    for k in sorted(tree):
        n, r, v, tr, a, st = tree[k]
        extra = f", {v} vertices, {tr} triangles" if v else ""
        extra += f", {a} arrows" if a else ""
        many = f"{n} entities, " if n > 1 else ""
        print(f"  {k}: {many}{r} rows{' (static)' if st else ''}{extra}")

    problems = []
    for p in ["/", "/study"]:
        if p not in n_chunks:
            problems.append(f"missing static entity {p}")
    if not any(p.startswith("/plots/U_D/") for p in n_chunks):
        problems.append("no U_D series under /plots/U_D/")
    modes = [p for p in n_chunks if p.endswith("/mode/skin")]
    if expect_mode and not modes:
        problems.append("no mode-shape mesh (/wing/.../mode/skin)")
    for p in modes:
        ghost = p[: -len("/mode/skin")] + "/ghost/skin"
        if vertices[p] == 0 or vertices[p] != vertices.get(ghost, 0):
            problems.append(f"{p}: {vertices[p]} vertices, ghost {vertices.get(ghost, 0)}")
    print(f"  mode shapes: {len(modes)} entities, {sum(vertices[p] for p in modes)} vertices over "
          f"{sum(rows[p] for p in modes)} rows (ghosts alike)")
    lifts = [p for p in n_chunks if p.endswith("/aero/box_lift")]
    for p in lifts:
        outlines = strips.get(p[: -len("/box_lift")] + "/boxes", 0)
        if arrows[p] != outlines:
            problems.append(f"{p}: {arrows[p]} lift arrows for {outlines} box outlines")
    if lifts:
        print(f"  box lift: {len(lifts)} Arrows3D entities, {sum(arrows[p] for p in lifts)} arrows")
    if expect_mode and not lifts:
        problems.append("no box-lift arrows (/wing/.../aero/box_lift)")
    anim = "/animation/skin"
    if anim in n_chunks:
        print(f"  animation {anim}: {rows[anim]} frames, {vertices[anim]} vertices, "
              f"timelines {sorted(timelines[anim])}")
    natural = sorted(p for p in n_chunks if p.startswith("/animation/natural_") and p.endswith("/skin"))
    for p in natural:
        print(f"  natural mode {p}: {rows[p]} frames, {vertices[p]} vertices, timelines {sorted(timelines[p])}")
        if rows[p] == 0 or vertices[p] != vertices.get(anim, -1):
            problems.append(f"{p}: {vertices[p]} vertices, the divergence animation {vertices.get(anim, 0)}")
    if expect_natural and not natural:
        problems.append("no natural-mode animation (/animation/natural_{k}/skin)")
    for pr in problems:
        print(f"rrd_readback: {path}: {pr}", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
