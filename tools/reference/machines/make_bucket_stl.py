#!/usr/bin/env python3
"""Writes excavator-20t-bucket.stl: the reference bucket's envelope, a convex
side profile (bucket frame: pin at the origin, x towards the teeth at 1.5 m,
z away from the opening) extruded across the bucket's 1.2 m width. The
cavity is filled: soil in the bucket is part of what must not collide.

Run from this folder: python3 make_bucket_stl.py"""

PROFILE = [  # (x, z) in metres, counter-clockwise seen from -y
    (1.50, 0.00),   # teeth
    (1.38, 0.20),
    (1.18, 0.40),
    (0.92, 0.53),
    (0.62, 0.58),
    (0.33, 0.53),
    (0.10, 0.40),
    (-0.06, 0.20),
    (-0.12, 0.00),  # hanger behind the pin
    (-0.08, -0.14),
    (0.06, -0.22),  # top of the opening; the lip runs from here to the teeth
]
HALF_WIDTH = 0.60


def cross2(o, a, b):
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def main():
    n = len(PROFILE)
    turns = [cross2(PROFILE[i], PROFILE[(i + 1) % n], PROFILE[(i + 2) % n]) for i in range(n)]
    assert all(t > 0 for t in turns) or all(t < 0 for t in turns), "profile must be convex"
    ccw_xz = turns[0] > 0
    cx = sum(p[0] for p in PROFILE) / n
    cz = sum(p[1] for p in PROFILE) / n
    tris = []
    for i in range(n):
        (ax, az), (bx, bz) = PROFILE[i], PROFILE[(i + 1) % n]
        a0, b0 = (ax, -HALF_WIDTH, az), (bx, -HALF_WIDTH, bz)
        a1, b1 = (ax, HALF_WIDTH, az), (bx, HALF_WIDTH, bz)
        tris += [(a0, b1, b0), (a0, a1, b1)]                      # side wall
        tris.append(((cx, HALF_WIDTH, cz), b1, a1))                # +y plate
        tris.append(((cx, -HALF_WIDTH, cz), a0, b0))               # -y plate
    if not ccw_xz:
        tris = [(a, c, b) for a, b, c in tris]

    def sub(u, v):
        return (u[0] - v[0], u[1] - v[1], u[2] - v[2])

    def cross(u, v):
        return (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])

    volume = sum(a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                 a[2] * (b[0] * c[1] - b[1] * c[0]) for a, b, c in tris) / 6
    if volume < 0:
        tris = [(a, c, b) for a, b, c in tris]
    with open("excavator-20t-bucket.stl", "w") as f:
        f.write("solid excavator-20t-bucket\n")
        for a, b, c in tris:
            nx, ny, nz = cross(sub(b, a), sub(c, a))
            length = (nx * nx + ny * ny + nz * nz) ** 0.5
            f.write("  facet normal %.6g %.6g %.6g\n    outer loop\n" % (nx / length, ny / length, nz / length))
            for v in (a, b, c):
                f.write("      vertex %.6f %.6f %.6f\n" % v)
            f.write("    endloop\n  endfacet\n")
        f.write("endsolid excavator-20t-bucket\n")
    print("wrote %d triangles, volume %.3f m^3" % (len(tris), abs(volume)))


if __name__ == "__main__":
    main()
