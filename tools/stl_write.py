"""Binary STL files for the mesh scripts (half_pipe_stl.py, silo_floor_stl.py, hopper_stl.py)."""

import struct


def write_binary_stl(path, header, facets):
    """Writes facets (triples of (x, y, z) corners) with an 80-byte header; normals are left
    zero, as Talus takes a facet's normal from its corners."""
    with open(path, "wb") as f:
        f.write(header.encode().ljust(80, b" ")[:80])
        f.write(struct.pack("<I", len(facets)))
        for tri in facets:
            f.write(struct.pack("<3f", 0.0, 0.0, 0.0))
            for p in tri:
                f.write(struct.pack("<3f", *p))
            f.write(b"\0\0")
